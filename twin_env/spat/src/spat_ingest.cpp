#include "vil/spat/spat_ingest.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vil/j2735/ieee1609.hpp"

namespace vil::spat {

namespace {

constexpr std::uint32_t kMinuteOfYearInvalid = 527040;
constexpr std::uint16_t kDSecondLeapMax = 60999;  // 60000..60999: leap second
constexpr std::uint16_t kDSecondUnavailable = 65535;

std::optional<twin::SignalPhase> colour_of(j2735::MovementPhase p) {
  using P = j2735::MovementPhase;
  switch (p) {
    case P::kPermissiveMovementAllowed:
    case P::kProtectedMovementAllowed: return twin::SignalPhase::kGreen;
    case P::kPermissiveClearance:
    case P::kProtectedClearance: return twin::SignalPhase::kYellow;
    case P::kStopThenProceed:
    case P::kStopAndRemain:
    case P::kPreMovement: return twin::SignalPhase::kRed;
    default: return std::nullopt;  // unavailable, dark, flashing caution: no phase to plan with
  }
}

// The end time a receiver plans with: likelyTime when known, else minEndTime.
std::optional<double> end_in_s(const j2735::TimeChangeDetails& t, const j2735::UtcTime& now) {
  if (t.likely_time && *t.likely_time != j2735::kTimeMarkUnknown) {
    return j2735::seconds_until(*t.likely_time, now);
  }
  return j2735::seconds_until(t.min_end_time, now);
}

// Milliseconds from `now` to the message's moy/DSecond (same year assumed).
double offset_ms(std::uint32_t moy, std::uint16_t dsecond, const j2735::UtcTime& now) {
  return (static_cast<double>(moy) - now.minute_of_year) * 60000.0 + (static_cast<double>(dsecond) - now.dsecond_ms);
}

}  // namespace

const char* to_string(Rejection r) {
  switch (r) {
    case Rejection::kNoMessageFrame: return "no_message_frame";
    case Rejection::kUndecodable: return "undecodable";
    case Rejection::kUnsupportedMessage: return "unsupported_message";
    case Rejection::kUnknownIntersection: return "unknown_intersection";
    case Rejection::kBadTimestamp: return "bad_timestamp";
    case Rejection::kImplausibleTiming: return "implausible_timing";
    case Rejection::kCount: break;
  }
  return "invalid";
}

std::uint64_t IngestCounters::rejected_total() const {
  std::uint64_t n = 0;
  for (auto r : rejected) {
    n += r;
  }
  return n;
}

SpatIngest::SpatIngest(IngestConfig config) : config_(std::move(config)) {}

const IngestIntersection* SpatIngest::find(std::uint16_t j2735_id) const {
  for (const auto& x : config_.intersections) {
    if (x.j2735_id == j2735_id) {
      return &x;
    }
  }
  return nullptr;
}

IngestResult SpatIngest::reject(Rejection why, std::string detail) {
  ++counters_.rejected[static_cast<std::size_t>(why)];
  return {IngestResult::Kind::kRejected, why, std::move(detail)};
}

IngestResult SpatIngest::ingest(const std::uint8_t* data, std::size_t size, const j2735::UtcTime& now) {
  ++counters_.received;
  auto at = j2735::locate_message_frame(data, size);
  if (!at) {
    return reject(Rejection::kNoMessageFrame, at.error().message);
  }
  counters_.wrapped += at.value().wrapped ? 1 : 0;
  counters_.truncated_wrapper += at.value().truncated ? 1 : 0;
  auto frame = j2735::decode_message_frame(data + at.value().offset, at.value().size);
  if (!frame) {
    return reject(Rejection::kUndecodable, frame.error().message);
  }
  if (frame.value().message_id == j2735::kSpatMessageId) {
    auto spat = j2735::decode_spat(frame.value().value);
    return spat ? take_spat(spat.value(), now) : reject(Rejection::kUndecodable, spat.error().message);
  }
  if (frame.value().message_id == j2735::kMapDataMessageId) {
    auto map = j2735::decode_map(frame.value().value);
    return map ? take_map(map.value()) : reject(Rejection::kUndecodable, map.error().message);
  }
  return reject(Rejection::kUnsupportedMessage, "messageId " + std::to_string(frame.value().message_id));
}

IngestResult SpatIngest::take_spat(const j2735::Spat& spat, const j2735::UtcTime& now) {
  scratch_.clear();
  for (const auto& x : spat.intersections) {
    const auto* known = find(x.id.id);
    if (known == nullptr) {
      return reject(Rejection::kUnknownIntersection, "intersection id " + std::to_string(x.id.id));
    }
    const std::string where = "intersection " + std::to_string(x.id.id) + ": ";
    if (x.time_stamp && *x.time_stamp > kDSecondLeapMax && *x.time_stamp != kDSecondUnavailable) {
      return reject(Rejection::kBadTimestamp, where + "timeStamp " + std::to_string(*x.time_stamp) + " is reserved");
    }
    if (x.moy && *x.moy != kMinuteOfYearInvalid && x.time_stamp && *x.time_stamp <= kDSecondLeapMax) {
      const double off_s = offset_ms(*x.moy, *x.time_stamp, now) / 1000.0;
      if (std::fabs(off_s) > config_.max_clock_offset_s) {
        return reject(Rejection::kBadTimestamp,
                      where + "moy/timeStamp " + std::to_string(off_s) + " s from the receiver's clock");
      }
    }
    for (const auto& m : x.states) {
      SignalGroupState s;
      s.intersection_id = known->id;
      s.signal_group = m.signal_group;
      if (auto lanes = lanes_by_group_.find(known->id); lanes != lanes_by_group_.end()) {
        if (auto it = lanes->second.find(m.signal_group); it != lanes->second.end()) {
          s.lane_indices = it->second;
        }
      }
      const auto& current = m.state_time_speed.front();
      const auto colour = colour_of(current.event_state);
      const auto end = current.timing ? end_in_s(*current.timing, now) : std::nullopt;
      if (colour && end) {
        if (*end < -config_.max_overdue_s || *end > config_.max_remaining_s) {
          return reject(Rejection::kImplausibleTiming, where + "signal group " + std::to_string(m.signal_group) +
                                                           ": end time " + std::to_string(*end) + " s from now");
        }
        const auto& t = *current.timing;
        const auto max_end = t.max_end_time ? j2735::seconds_until(*t.max_end_time, now) : std::nullopt;
        const auto min_end = j2735::seconds_until(t.min_end_time, now);
        if (max_end && min_end && *max_end < *min_end) {
          return reject(Rejection::kImplausibleTiming,
                        where + "signal group " + std::to_string(m.signal_group) + ": maxEndTime before minEndTime");
        }
        s.available = true;
        s.phase = *colour;
        s.remaining_s = std::max(0.0, *end);
        double previous_end = *end;
        for (std::size_t k = 1; k < m.state_time_speed.size(); ++k) {
          const auto& e = m.state_time_speed[k];
          const auto c = colour_of(e.event_state);
          const auto e_end = e.timing ? end_in_s(*e.timing, now) : std::nullopt;
          if (!c || !e_end || *e_end < previous_end) {
            break;
          }
          s.next_phases.push_back({*c, *e_end - previous_end});
          previous_end = *e_end;
        }
      }
      scratch_.push_back(std::move(s));
    }
  }
  signals_.swap(scratch_);
  ++counters_.spat_decoded;
  return {IngestResult::Kind::kSpat, Rejection::kCount, {}};
}

IngestResult SpatIngest::take_map(const j2735::MapData& map) {
  for (const auto& g : map.intersections) {
    const auto* known = find(g.id.id);
    if (known == nullptr) {
      continue;  // a MAP may describe more intersections than this adapter follows
    }
    auto& groups = lanes_by_group_[known->id];
    groups.clear();
    for (const auto& lane : g.lanes) {
      const auto at = std::find(known->lane_ids.begin(), known->lane_ids.end(), lane.lane_id);
      if (!lane.ingress_path || at == known->lane_ids.end()) {
        continue;
      }
      const int route_lane = static_cast<int>(at - known->lane_ids.begin());
      for (const auto& c : lane.connects_to) {
        if (c.signal_group) {
          auto& lanes = groups[*c.signal_group];
          if (std::find(lanes.begin(), lanes.end(), route_lane) == lanes.end()) {
            lanes.push_back(route_lane);
          }
        }
      }
    }
  }
  ++counters_.map_decoded;
  return {IngestResult::Kind::kMap, Rejection::kCount, {}};
}

std::string SpatIngest::counters_text() const {
  std::ostringstream out;
  out << "received=" << counters_.received << " spat=" << counters_.spat_decoded << " map=" << counters_.map_decoded
      << " wrapped=" << counters_.wrapped << " rejected=" << counters_.rejected_total();
  for (std::size_t r = 0; r < counters_.rejected.size(); ++r) {
    if (counters_.rejected[r] > 0) {
      out << " " << to_string(static_cast<Rejection>(r)) << "=" << counters_.rejected[r];
    }
  }
  return out.str();
}

}  // namespace vil::spat
