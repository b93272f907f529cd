#pragma once

// The DSRC adapter's core (vil-spat-ingest): one UDP packet in, the signal
// states it carries out, every rejection counted by reason. No sockets, no
// clock: the node passes the packet and the UTC time it arrived.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "vil/j2735/j2735.hpp"
#include "vil/j2735/time_mark.hpp"
#include "vil/twin/signal_plan.hpp"

namespace vil::spat {

struct IngestIntersection {
  std::uint16_t j2735_id = 0;
  std::string id;                      // the scenario's intersection id (I1)
  std::vector<std::uint8_t> lane_ids;  // MAP laneID of route lane 0, 1, ...
};

// spat_ingest.yaml's `ingest` section: no value here.
struct IngestConfig {
  std::vector<IngestIntersection> intersections;
  double max_remaining_s{};     // a longer remaining time is implausible
  double max_clock_offset_s{};  // message timestamp against the receiver's UTC
  double max_overdue_s{};       // an end time this far in the past is implausible
};

enum class Rejection : std::uint8_t {
  kNoMessageFrame,       // neither a bare MessageFrame nor a 1609.2-wrapped one
  kUndecodable,          // not valid UPER (or a value out of its range)
  kUnsupportedMessage,   // a MessageFrame other than SPaT or MAP
  kUnknownIntersection,  // no configured intersection has its id
  kBadTimestamp,         // moy/timeStamp too far from the receiver's clock, or reserved
  kImplausibleTiming,    // end time overdue or too far ahead, or minEndTime after maxEndTime
  kCount
};
const char* to_string(Rejection r);

struct IngestCounters {
  std::uint64_t received = 0;
  std::uint64_t spat_decoded = 0;
  std::uint64_t map_decoded = 0;
  std::uint64_t wrapped = 0;            // found inside IEEE 1609.2
  std::uint64_t truncated_wrapper = 0;  // ... whose declared length exceeded the packet
  std::array<std::uint64_t, static_cast<std::size_t>(Rejection::kCount)> rejected{};
  std::uint64_t rejected_total() const;
};

// One signal group of a known intersection, as the packet reports it now.
struct SignalGroupState {
  std::string intersection_id;
  int signal_group = 0;
  std::vector<int> lane_indices;  // from the last MAP; empty before one arrives
  bool available = false;         // false: the phase or its end time is unknown
  twin::SignalPhase phase = twin::SignalPhase::kRed;
  double remaining_s = 0.0;
  std::vector<twin::PhaseSpan> next_phases;  // from the predicted movement events
};

struct IngestResult {
  enum class Kind { kSpat, kMap, kRejected } kind = Kind::kRejected;
  Rejection rejection = Rejection::kNoMessageFrame;
  std::string detail;  // for the rejection's log line
};

class SpatIngest {
 public:
  explicit SpatIngest(IngestConfig config);

  IngestResult ingest(const std::uint8_t* data, std::size_t size, const j2735::UtcTime& now);
  // The signal groups of the last accepted SPaT.
  const std::vector<SignalGroupState>& signals() const { return signals_; }
  const IngestCounters& counters() const { return counters_; }
  std::string counters_text() const;  // "received=... spat=... rejected{reason=n ...}"

 private:
  IngestResult reject(Rejection why, std::string detail);
  IngestResult take_spat(const j2735::Spat& spat, const j2735::UtcTime& now);
  IngestResult take_map(const j2735::MapData& map);
  const IngestIntersection* find(std::uint16_t j2735_id) const;

  IngestConfig config_;
  IngestCounters counters_;
  std::vector<SignalGroupState> signals_, scratch_;
  // Per intersection id: signal group -> route lanes, from MAP.
  std::map<std::string, std::map<int, std::vector<int>>> lanes_by_group_;
};

}  // namespace vil::spat
