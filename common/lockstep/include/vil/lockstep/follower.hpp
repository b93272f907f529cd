#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "vil/lockstep/protocol.hpp"

namespace vil::lockstep {

// When a follower next has work: every tick (a process with a CAN link takes
// its frames in the tick they arrive), or the earliest next due time of its
// tasks (none: every tick).
struct WorkPlan {
  bool every_tick = false;
  std::optional<std::int64_t> next_due_ns;
};

// The tick after `tick` in which a follower with `plan` works next. Every
// process works on tick 1, whose manifest lists the handshake's acks.
std::uint64_t next_work_tick(const Tick& tick, const WorkPlan& plan);

// A follower's side of the protocol. Driving it: on_tick() for every tick
// received, then step() until it says kWait; on kWork the node sets its
// clock to the tick's time, releases the manifest, runs its due tasks unless
// the tick is the closing one (or the handshake) and publishes acknowledge().
class Follower {
 public:
  explicit Follower(std::string self) : self_(std::move(self)) {}

  // A tick received; an older one than the tick held, or one already done, is dropped.
  void on_tick(const Tick& tick);
  bool has_pending() const { return pending_.has_value(); }

  enum class Action {
    kWait,  // no tick, or the tick's samples (or, at start-up, the peers' endpoints) are not all here
    kSkip,  // a tick before the next one with work: done, without work or acknowledgement
    kWork,  // work on pending() and acknowledge it
  };
  struct Step {
    Action action = Action::kWait;
    // kWait on a tick: what it waits for.
    std::string waiting_for;
  };
  Step step(const Holdings& holdings);
  // The tick step() said to work on.
  const Tick& pending() const { return *pending_; }
  // Ends the work on pending(): what the process published while it worked,
  // and when it has work next. The returned ack's source and sequence number
  // are filled in by the transport.
  Ack acknowledge(Manifest published, const WorkPlan& plan);

  std::uint64_t ticks_completed() const { return ticks_completed_; }

 private:
  std::string self_;
  std::optional<Tick> pending_;
  std::uint64_t ticks_completed_ = 0;
  std::uint64_t next_work_tick_ = 0;
  bool acked_any_ = false;
};

}  // namespace vil::lockstep
