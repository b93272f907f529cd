#include <algorithm>

#include "vil/node/node_runtime.hpp"

namespace vil::node {

void NodeRuntime::add_counter(std::string name, const std::uint64_t* value) {
  msg::Counter c;
  c.name(name);
  heartbeat_.counters().push_back(std::move(c));
  counters_.emplace_back(std::move(name), value);
}

void NodeRuntime::set_health(msg::HealthState state, std::string detail) {
  heartbeat_.state(state);
  if (heartbeat_.detail() != detail) {
    heartbeat_.detail(std::move(detail));
  }
}

// Every process of the project and of this run: a process that joins a run
// it is not part of (a recorder, the SPaT ingest) is still heard.
std::vector<std::string> NodeRuntime::heartbeat_peers() const {
  std::vector<std::string> peers(std::begin(dds::process::kAll), std::end(dds::process::kAll));
  for (const auto& process : options_.run_processes) {
    if (std::find(peers.begin(), peers.end(), process) == peers.end()) peers.push_back(process);
  }
  return peers;
}

void NodeRuntime::publish_heartbeat(std::int64_t /*now_ns*/) {
  heartbeat_.peers_matched(participant_->writers_matched(options_.run_processes, nullptr));
  for (std::size_t i = 0; i < counters_.size(); ++i) heartbeat_.counters()[i].value(*counters_[i].second);
  peers_ever_matched_ = peers_ever_matched_ || heartbeat_.peers_matched();
  heartbeat_writer_->publish(heartbeat_);
}

}  // namespace vil::node
