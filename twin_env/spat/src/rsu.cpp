#include "vil/spat/rsu.hpp"

#include <cmath>

namespace vil::spat {

namespace {

constexpr std::uint16_t kFixedTimeOperation = 1U << (15 - 5);  // IntersectionStatusObject bit 5
constexpr std::uint8_t kFullConfidence = 15;                   // TimeIntervalConfidence: 100 %

j2735::MovementPhase movement_of(twin::SignalPhase colour, char state) {
  switch (colour) {
    case twin::SignalPhase::kGreen:
      return state == 'g' ? j2735::MovementPhase::kPermissiveMovementAllowed
                          : j2735::MovementPhase::kProtectedMovementAllowed;
    case twin::SignalPhase::kYellow: return j2735::MovementPhase::kProtectedClearance;
    case twin::SignalPhase::kRed: return j2735::MovementPhase::kStopAndRemain;
  }
  return j2735::MovementPhase::kUnavailable;
}

j2735::MovementEvent event(j2735::MovementPhase phase, std::optional<std::uint16_t> start, std::uint16_t end) {
  j2735::TimeChangeDetails t;
  t.start_time = start;
  t.min_end_time = end;
  t.max_end_time = end;
  t.likely_time = end;
  t.confidence = kFullConfidence;
  return {phase, t, {}, {}};
}

j2735::MovementState movement(const PlannedIntersection& x, const twin::ProgrammePosition& at, int link,
                              const j2735::UtcTime& now) {
  j2735::MovementState m;
  m.signal_group = static_cast<std::uint8_t>(link + 1);
  const auto timing = twin::link_timing(x.phases, link, at.phase_index, at.time_left_s);
  if (!timing) {  // a dark link ('o'): no timing to give
    m.state_time_speed.push_back({j2735::MovementPhase::kDark, std::nullopt, {}, {}});
    return m;
  }
  const auto& t = timing.value();
  const char state = x.phases[static_cast<std::size_t>(at.phase_index)].state[static_cast<std::size_t>(link)];
  double end_s = t.remaining_s;
  m.state_time_speed.push_back(event(movement_of(t.phase, state), std::nullopt, j2735::time_mark_after(now, end_s)));
  for (const auto& next : t.next) {
    const auto start = j2735::time_mark_after(now, end_s);
    end_s += next.duration_s;
    m.state_time_speed.push_back(event(movement_of(next.phase, 'G'), start, j2735::time_mark_after(now, end_s)));
  }
  return m;
}

}  // namespace

twin::ProgrammePosition plan_position(const PlannedIntersection& x, double unix_s) {
  return twin::position_at_cycle_time(x.phases, unix_s - x.offset_s);
}

j2735::Spat rsu_spat(const std::vector<const PlannedIntersection*>& lights, std::int64_t unix_ns,
                     std::uint8_t revision) {
  const auto now = j2735::utc_from_unix_ns(unix_ns);
  const double unix_s = static_cast<double>(unix_ns / 1'000'000) * 1e-3;  // the millisecond the message states
  j2735::Spat spat;
  spat.time_stamp = now.minute_of_year;
  for (const auto* x : lights) {
    j2735::IntersectionState s;
    s.id = {std::nullopt, x->j2735_id};
    s.revision = revision;
    s.status = kFixedTimeOperation;
    s.moy = now.minute_of_year;
    s.time_stamp = now.dsecond_ms;
    const auto at = plan_position(*x, unix_s);
    for (int link = 0; link < x->link_count(); ++link) {
      s.states.push_back(movement(*x, at, link, now));
    }
    spat.intersections.push_back(std::move(s));
  }
  return spat;
}

j2735::MapData rsu_map(const std::vector<const PlannedIntersection*>& lights, std::uint8_t revision) {
  constexpr std::int32_t kLaneWidthCm = 320;
  constexpr std::int32_t kApproachLengthCm = 10000;
  j2735::MapData map;
  map.msg_issue_revision = revision;
  for (const auto* x : lights) {
    j2735::MapIntersection g;
    g.id = {std::nullopt, x->j2735_id};
    g.revision = revision;
    g.lane_width_cm = kLaneWidthCm;
    for (std::size_t lane = 0; lane < x->through_links.size(); ++lane) {
      const auto width = static_cast<std::int32_t>(lane) * kLaneWidthCm;
      j2735::MapLane in;
      in.lane_id = static_cast<std::uint8_t>(lane + 1);
      in.ingress_approach = 1;
      in.ingress_path = true;
      in.nodes = {{-kLaneWidthCm / 2, -width - kLaneWidthCm / 2}, {-kApproachLengthCm, 0}};
      const auto group = static_cast<std::uint8_t>(x->through_links[lane] + 1);
      in.connects_to.push_back({static_cast<std::uint8_t>(lane + 11), std::nullopt, std::nullopt, group, {}, {}});
      j2735::MapLane out;
      out.lane_id = static_cast<std::uint8_t>(lane + 11);
      out.egress_approach = 2;
      out.egress_path = true;
      out.nodes = {{kLaneWidthCm / 2, -width - kLaneWidthCm / 2}, {kApproachLengthCm, 0}};
      g.lanes.push_back(std::move(in));
      g.lanes.push_back(std::move(out));
    }
    map.intersections.push_back(std::move(g));
  }
  return map;
}

}  // namespace vil::spat
