#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vil::lockstep {

// The lockstep protocol as plain values (docs/architecture.md, "Lockstep"):
// the time master (vil-twin) sends ticks, each listing in its manifest the
// newest sample of every (source, topic) published before it; a follower
// works on a tick once it holds every sample the manifest lists, then
// acknowledges with what it published and the next tick it has work in.
// The node runtime carries these values over clock/tick and clock/ack.

// The topic the acknowledgements travel on: the master lists each ack in the
// next manifest, so a recorder holds every ack but those of the closing tick.
inline constexpr const char* kAckTopic = "clock/ack";

struct SampleRef {
  std::string topic;
  std::string source;
  std::uint64_t sequence_number = 0;

  bool operator==(const SampleRef& o) const {
    return topic == o.topic && source == o.source && sequence_number == o.sequence_number;
  }
};

using Manifest = std::vector<SampleRef>;

struct Tick {
  std::uint64_t tick = 0;
  std::int64_t sim_time_ns = 0;
  std::int64_t step_ns = 0;
  Manifest manifest;
  bool final_tick = false;
  // The followers that work on (and acknowledge) this tick; the others skip it.
  std::vector<std::string> working;
};

struct Ack {
  std::string source;
  // The ack's own sequence number on kAckTopic.
  std::uint64_t sequence_number = 0;
  std::uint64_t tick = 0;
  Manifest published;
  std::uint64_t next_tick = 0;
};

// What a process holds, as the protocol asks it; the node answers from its
// DDS readers and its other links (a CAN bus).
class Holdings {
 public:
  virtual ~Holdings() = default;
  // Whether the process holds `ref` (every one of its receivers of ref.topic
  // has ref.sequence_number from ref.source, or it has no receiver of it).
  virtual bool holds(const SampleRef& ref) const = 0;
  // Start-up: whether every writer and reader of the process has matched
  // those of its peers; otherwise `missing` names what has not.
  virtual bool matched(std::string& missing) const = 0;
};

// The first sample of `manifest` from another source than `self` that the
// process does not hold; nullptr when it holds them all.
const SampleRef* first_missing(const Manifest& manifest, const std::string& self, const Holdings& holdings);

std::string describe(const SampleRef& ref);

}  // namespace vil::lockstep
