#include "vil/lockstep/master.hpp"

#include <algorithm>

#include "vil/lockstep/watermarks.hpp"

namespace vil::lockstep {

Master::Master(std::string self, std::vector<std::string> peers, std::uint64_t last_working_tick)
    : self_(std::move(self)), peers_(std::move(peers)), last_working_tick_(last_working_tick) {
  peers_.erase(std::remove(peers_.begin(), peers_.end(), self_), peers_.end());
}

const Tick& Master::handshake() {
  tick_ = Tick{};
  acked_by_.clear();
  return tick_;
}

void Master::on_ack(const Ack& ack) {
  if (ack.tick != tick_.tick || std::find(acked_by_.begin(), acked_by_.end(), ack.source) != acked_by_.end()) {
    return;
  }
  acked_by_.push_back(ack.source);
  auto peer = std::find_if(next_tick_of_peer_.begin(), next_tick_of_peer_.end(),
                           [&](const auto& entry) { return entry.first == ack.source; });
  if (peer == next_tick_of_peer_.end()) {
    next_tick_of_peer_.emplace_back(ack.source, ack.next_tick);
  } else {
    peer->second = ack.next_tick;
  }
  peer_refs_.insert(peer_refs_.end(), ack.published.begin(), ack.published.end());
  peer_refs_.push_back(SampleRef{kAckTopic, ack.source, ack.sequence_number});
}

bool Master::awaits_ack_from(const std::string& peer) const {
  if (tick_.final_tick) return true;
  const auto it = std::find_if(next_tick_of_peer_.begin(), next_tick_of_peer_.end(),
                               [&](const auto& entry) { return entry.first == peer; });
  return it == next_tick_of_peer_.end() || it->second <= tick_.tick;
}

bool Master::acked(const std::string& peer) const {
  return !awaits_ack_from(peer) || std::find(acked_by_.begin(), acked_by_.end(), peer) != acked_by_.end();
}

bool Master::all_acked() const {
  return std::all_of(peers_.begin(), peers_.end(), [&](const std::string& p) { return acked(p); });
}

std::vector<std::string> Master::late() const {
  std::vector<std::string> out;
  for (const auto& p : peers_) {
    if (!acked(p)) out.push_back(p);
  }
  return out;
}

void Master::finish_after(std::uint64_t k) {
  last_working_tick_ = std::min(last_working_tick_, k);
}

const Tick& Master::make_tick(std::uint64_t k, std::int64_t sim_time_ns, std::int64_t step_ns,
                              const Manifest& own_published) {
  // Acknowledgements arrive in any order; the watermarks are sorted, which keeps runs bit-identical.
  for (const auto& ref : peer_refs_) raise_watermark(watermarks_, ref);
  for (const auto& ref : own_published) raise_watermark(watermarks_, ref);
  peer_refs_.clear();
  tick_.tick = k;
  tick_.sim_time_ns = sim_time_ns;
  tick_.step_ns = step_ns;
  tick_.final_tick = is_final(k);
  tick_.manifest = watermarks_;
  acked_by_.clear();
  tick_.working.clear();
  for (const auto& p : peers_) {
    if (awaits_ack_from(p)) tick_.working.push_back(p);
  }
  return tick_;
}

}  // namespace vil::lockstep
