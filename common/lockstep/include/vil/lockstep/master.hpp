#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "vil/lockstep/protocol.hpp"

namespace vil::lockstep {

// The time master's side of the protocol. Tick 0 is the start-up handshake;
// ticks 1..last_working_tick are the run; one closing tick follows the last
// working one: no work, but its manifest lists what was published during the
// last working tick, so every process (and a recorder) receives it before it
// exits. Driving it, per tick k:
//   hold required(), run the master's tasks if works_on(k),
//   publish make_tick(k, ...), feed on_ack() until all_acked().
class Master {
 public:
  // last_working_tick: UINT64_MAX - 1 runs until finish_after().
  Master(std::string self, std::vector<std::string> peers, std::uint64_t last_working_tick);

  // Tick 0; every peer acknowledges it once its endpoints have matched.
  const Tick& handshake();
  // An acknowledgement: taken if it is the first of its source for the
  // awaited tick, ignored otherwise (a duplicate, a late one).
  void on_ack(const Ack& ack);
  bool all_acked() const;
  // The peers the awaited tick waits for that have not acknowledged it.
  std::vector<std::string> late() const;
  std::uint64_t awaited_tick() const { return tick_.tick; }

  // What the master must hold before it works on the next tick: what its
  // peers published, and their acknowledgements.
  const Manifest& required() const { return peer_refs_; }
  bool works_on(std::uint64_t k) const { return k <= last_working_tick_; }
  // Ends the run in order: k becomes the last working tick (if it is earlier).
  void finish_after(std::uint64_t k);
  bool is_final(std::uint64_t k) const { return k == last_working_tick_ + 1; }
  // Tick k as it is published, once the master's own work on it is done
  // (own_published: what the master published since the last tick).
  const Tick& make_tick(std::uint64_t k, std::int64_t sim_time_ns, std::int64_t step_ns, const Manifest& own_published);

 private:
  bool awaits_ack_from(const std::string& peer) const;
  bool acked(const std::string& peer) const;

  std::string self_;
  std::vector<std::string> peers_;
  std::uint64_t last_working_tick_;
  Tick tick_;
  std::vector<std::string> acked_by_;
  Manifest peer_refs_;
  Manifest watermarks_;
  std::vector<std::pair<std::string, std::uint64_t>> next_tick_of_peer_;
};

}  // namespace vil::lockstep
