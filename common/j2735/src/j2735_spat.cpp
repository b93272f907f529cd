// SPAT: the C++ model to and from asn1c's structures.
#include <SPAT.h>

#include <tuple>

#include "asn_util.hpp"
#include "regional.hpp"
#include "vil/j2735/j2735.hpp"

namespace vil::j2735 {

using detail::add;
using detail::alloc;
using detail::from_opt;
using detail::from_string;
using detail::opt_string;
using detail::opt_value;

bool TimeChangeDetails::operator==(const TimeChangeDetails& o) const {
  return std::tie(start_time, min_end_time, max_end_time, likely_time, confidence, next_time) ==
         std::tie(o.start_time, o.min_end_time, o.max_end_time, o.likely_time, o.confidence, o.next_time);
}
bool AdvisorySpeed::operator==(const AdvisorySpeed& o) const {
  return std::tie(type, speed, confidence, distance, restriction_class, regional) ==
         std::tie(o.type, o.speed, o.confidence, o.distance, o.restriction_class, o.regional);
}
bool ConnectionManeuverAssist::operator==(const ConnectionManeuverAssist& o) const {
  return std::tie(connection_id, queue_length, available_storage_length, wait_on_stop, ped_bicycle_detect, regional) ==
         std::tie(o.connection_id, o.queue_length, o.available_storage_length, o.wait_on_stop, o.ped_bicycle_detect,
                  o.regional);
}
bool MovementEvent::operator==(const MovementEvent& o) const {
  return std::tie(event_state, timing, speeds, regional) == std::tie(o.event_state, o.timing, o.speeds, o.regional);
}
bool MovementState::operator==(const MovementState& o) const {
  return std::tie(movement_name, signal_group, state_time_speed, maneuver_assist_list, regional) ==
         std::tie(o.movement_name, o.signal_group, o.state_time_speed, o.maneuver_assist_list, o.regional);
}
bool IntersectionState::operator==(const IntersectionState& o) const {
  return std::tie(name, id, revision, status, moy, time_stamp, enabled_lanes, states, maneuver_assist_list, regional) ==
         std::tie(o.name, o.id, o.revision, o.status, o.moy, o.time_stamp, o.enabled_lanes, o.states,
                  o.maneuver_assist_list, o.regional);
}
bool Spat::operator==(const Spat& o) const {
  return std::tie(time_stamp, name, intersections, regional) ==
         std::tie(o.time_stamp, o.name, o.intersections, o.regional);
}

namespace {

// ---- model -> asn1c ----

TimeChangeDetails_t* to_asn(const TimeChangeDetails& t) {
  auto* a = alloc<TimeChangeDetails_t>();
  a->startTime = opt_value<TimeMark_t>(t.start_time);
  a->minEndTime = t.min_end_time;
  a->maxEndTime = opt_value<TimeMark_t>(t.max_end_time);
  a->likelyTime = opt_value<TimeMark_t>(t.likely_time);
  a->confidence = opt_value<TimeIntervalConfidence_t>(t.confidence);
  a->nextTime = opt_value<TimeMark_t>(t.next_time);
  return a;
}

AdvisorySpeed_t* to_asn(const AdvisorySpeed& s) {
  auto* a = alloc<AdvisorySpeed_t>();
  a->type = s.type;
  a->speed = opt_value<SpeedAdvice_t>(s.speed);
  a->confidence = opt_value<SpeedConfidence_t>(s.confidence);
  a->distance = opt_value<ZoneLength_t>(s.distance);
  a->Class = opt_value<RestrictionClassID_t>(s.restriction_class);
  a->regional = detail::regional_to_asn(s.regional);
  return a;
}

ConnectionManeuverAssist_t* to_asn(const ConnectionManeuverAssist& m) {
  auto* a = alloc<ConnectionManeuverAssist_t>();
  a->connectionID = m.connection_id;
  a->queueLength = opt_value<ZoneLength_t>(m.queue_length);
  a->availableStorageLength = opt_value<ZoneLength_t>(m.available_storage_length);
  a->waitOnStop = opt_value<WaitOnStopline_t>(m.wait_on_stop);
  a->pedBicycleDetect = opt_value<PedestrianBicycleDetect_t>(m.ped_bicycle_detect);
  a->regional = detail::regional_to_asn(m.regional);
  return a;
}

ManeuverAssistList* assist_to_asn(const std::vector<ConnectionManeuverAssist>& list) {
  if (list.empty()) {
    return nullptr;
  }
  auto* a = alloc<ManeuverAssistList>();
  for (const auto& m : list) {
    add(a->list, to_asn(m));
  }
  return a;
}

MovementEvent_t* to_asn(const MovementEvent& e) {
  auto* a = alloc<MovementEvent_t>();
  a->eventState = static_cast<long>(e.event_state);
  a->timing = e.timing ? to_asn(*e.timing) : nullptr;
  if (!e.speeds.empty()) {
    a->speeds = alloc<AdvisorySpeedList>();
    for (const auto& s : e.speeds) {
      add(a->speeds->list, to_asn(s));
    }
  }
  a->regional = detail::regional_to_asn(e.regional);
  return a;
}

MovementState_t* to_asn(const MovementState& m) {
  auto* a = alloc<MovementState_t>();
  a->movementName = opt_string(m.movement_name);
  a->signalGroup = m.signal_group;
  for (const auto& e : m.state_time_speed) {
    add(a->state_time_speed.list, to_asn(e));
  }
  a->maneuverAssistList = assist_to_asn(m.maneuver_assist_list);
  a->regional = detail::regional_to_asn(m.regional);
  return a;
}

IntersectionState_t* to_asn(const IntersectionState& x) {
  auto* a = alloc<IntersectionState_t>();
  a->name = opt_string(x.name);
  detail::reference_to_asn(x.id, a->id);
  a->revision = x.revision;
  detail::set_bits(a->status, x.status, 16);
  a->moy = opt_value<MinuteOfTheYear_t>(x.moy);
  a->timeStamp = opt_value<DSecond_t>(x.time_stamp);
  if (!x.enabled_lanes.empty()) {
    a->enabledLanes = alloc<EnabledLaneList>();
    for (auto lane : x.enabled_lanes) {
      add(a->enabledLanes->list, opt_value<LaneID_t>(std::optional<long>(lane)));
    }
  }
  for (const auto& m : x.states) {
    add(a->states.list, to_asn(m));
  }
  a->maneuverAssistList = assist_to_asn(x.maneuver_assist_list);
  a->regional = detail::regional_to_asn(x.regional);
  return a;
}

void to_asn(const Spat& s, SPAT_t& a) {
  a.timeStamp = opt_value<MinuteOfTheYear_t>(s.time_stamp);
  a.name = opt_string(s.name);
  for (const auto& x : s.intersections) {
    add(a.intersections.list, to_asn(x));
  }
  a.regional = detail::regional_to_asn(s.regional);
}

// ---- asn1c -> model ----

TimeChangeDetails from_asn(const TimeChangeDetails_t& a) {
  TimeChangeDetails t;
  t.start_time = from_opt<std::uint16_t>(a.startTime);
  t.min_end_time = static_cast<std::uint16_t>(a.minEndTime);
  t.max_end_time = from_opt<std::uint16_t>(a.maxEndTime);
  t.likely_time = from_opt<std::uint16_t>(a.likelyTime);
  t.confidence = from_opt<std::uint8_t>(a.confidence);
  t.next_time = from_opt<std::uint16_t>(a.nextTime);
  return t;
}

AdvisorySpeed from_asn(const AdvisorySpeed_t& a) {
  AdvisorySpeed s;
  s.type = static_cast<std::uint8_t>(a.type);
  s.speed = from_opt<std::uint16_t>(a.speed);
  s.confidence = from_opt<std::uint8_t>(a.confidence);
  s.distance = from_opt<std::uint16_t>(a.distance);
  s.restriction_class = from_opt<std::uint8_t>(a.Class);
  s.regional = detail::regional_from_asn(a.regional);
  return s;
}

ConnectionManeuverAssist from_asn(const ConnectionManeuverAssist_t& a) {
  ConnectionManeuverAssist m;
  m.connection_id = static_cast<std::uint8_t>(a.connectionID);
  m.queue_length = from_opt<std::uint16_t>(a.queueLength);
  m.available_storage_length = from_opt<std::uint16_t>(a.availableStorageLength);
  m.wait_on_stop = from_opt<bool>(a.waitOnStop);
  m.ped_bicycle_detect = from_opt<bool>(a.pedBicycleDetect);
  m.regional = detail::regional_from_asn(a.regional);
  return m;
}

std::vector<ConnectionManeuverAssist> assist_from_asn(const ManeuverAssistList* list) {
  std::vector<ConnectionManeuverAssist> out;
  if (list != nullptr) {
    for (int i = 0; i < list->list.count; ++i) {
      out.push_back(from_asn(*list->list.array[i]));
    }
  }
  return out;
}

MovementEvent from_asn(const MovementEvent_t& a) {
  MovementEvent e;
  e.event_state = static_cast<MovementPhase>(a.eventState);
  if (a.timing != nullptr) {
    e.timing = from_asn(*a.timing);
  }
  if (a.speeds != nullptr) {
    for (int i = 0; i < a.speeds->list.count; ++i) {
      e.speeds.push_back(from_asn(*a.speeds->list.array[i]));
    }
  }
  e.regional = detail::regional_from_asn(a.regional);
  return e;
}

MovementState from_asn(const MovementState_t& a) {
  MovementState m;
  m.movement_name = from_string(a.movementName);
  m.signal_group = static_cast<std::uint8_t>(a.signalGroup);
  for (int i = 0; i < a.state_time_speed.list.count; ++i) {
    m.state_time_speed.push_back(from_asn(*a.state_time_speed.list.array[i]));
  }
  m.maneuver_assist_list = assist_from_asn(a.maneuverAssistList);
  m.regional = detail::regional_from_asn(a.regional);
  return m;
}

IntersectionState from_asn(const IntersectionState_t& a) {
  IntersectionState x;
  x.name = from_string(a.name);
  x.id = detail::reference_from_asn(a.id);
  x.revision = static_cast<std::uint8_t>(a.revision);
  x.status = detail::from_bits(a.status);
  x.moy = from_opt<std::uint32_t>(a.moy);
  x.time_stamp = from_opt<std::uint16_t>(a.timeStamp);
  if (a.enabledLanes != nullptr) {
    for (int i = 0; i < a.enabledLanes->list.count; ++i) {
      x.enabled_lanes.push_back(static_cast<std::uint8_t>(*a.enabledLanes->list.array[i]));
    }
  }
  for (int i = 0; i < a.states.list.count; ++i) {
    x.states.push_back(from_asn(*a.states.list.array[i]));
  }
  x.maneuver_assist_list = assist_from_asn(a.maneuverAssistList);
  x.regional = detail::regional_from_asn(a.regional);
  return x;
}

Spat from_asn(const SPAT_t& a) {
  Spat s;
  s.time_stamp = from_opt<std::uint32_t>(a.timeStamp);
  s.name = from_string(a.name);
  for (int i = 0; i < a.intersections.list.count; ++i) {
    s.intersections.push_back(from_asn(*a.intersections.list.array[i]));
  }
  s.regional = detail::regional_from_asn(a.regional);
  return s;
}

}  // namespace

core::Result<Spat> decode_spat(const std::vector<std::uint8_t>& uper) {
  detail::AsnOwned<SPAT_t> a(asn_DEF_SPAT);
  try {
    if (auto ok = detail::decode_uper(asn_DEF_SPAT, a, uper.data(), uper.size(), detail::Check::kConstraints); !ok) {
      return ok.error();
    }
    return from_asn(*a.get());
  } catch (const std::bad_alloc&) {
    return core::make_error("SPAT: out of memory while decoding");
  }
}

core::Result<std::vector<std::uint8_t>> encode_spat(const Spat& spat) {
  detail::AsnOwned<SPAT_t> a(asn_DEF_SPAT);
  try {
    *a.out() = alloc<SPAT_t>();
    to_asn(spat, *a.get());
    return detail::encode_uper(asn_DEF_SPAT, a.get());
  } catch (const std::bad_alloc&) {
    return core::make_error("SPAT: out of memory while encoding");
  }
}

}  // namespace vil::j2735
