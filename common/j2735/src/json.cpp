#include "vil/j2735/json.hpp"

#include <string>

#include "vil/j2735/ieee1609.hpp"

namespace vil::j2735 {

namespace {

using json = nlohmann::ordered_json;

template <class T>
void field(json& o, const char* name, const std::optional<T>& v) {
  if (v) o[name] = static_cast<long long>(*v);
}

json reference(const IntersectionReference& r) {
  json o{{"id", r.id}};
  field(o, "region", r.region);
  return o;
}

json event(const MovementEvent& e) {
  json o{{"eventState", to_string(e.event_state)}};
  if (e.timing) {
    field(o, "startTime", e.timing->start_time);
    o["minEndTime"] = e.timing->min_end_time;
    field(o, "maxEndTime", e.timing->max_end_time);
    field(o, "likelyTime", e.timing->likely_time);
    field(o, "confidence", e.timing->confidence);
    field(o, "nextTime", e.timing->next_time);
  }
  return o;
}

json error(const std::string& why) {
  return json{{"error", why}};
}

}  // namespace

json to_json(const Spat& spat) {
  json o{{"messageId", kSpatMessageId}};
  field(o, "timeStamp", spat.time_stamp);
  if (spat.name) o["name"] = *spat.name;
  auto intersections = json::array();
  for (const auto& x : spat.intersections) {
    json i = reference(x.id);
    i["revision"] = static_cast<int>(x.revision);
    i["status"] = x.status;
    field(i, "moy", x.moy);
    field(i, "timeStamp", x.time_stamp);
    auto states = json::array();
    for (const auto& state : x.states) {
      auto events = json::array();
      for (const auto& e : state.state_time_speed) events.push_back(event(e));
      states.push_back(json{{"signalGroup", static_cast<int>(state.signal_group)}, {"events", events}});
    }
    i["states"] = states;
    intersections.push_back(i);
  }
  o["intersections"] = intersections;
  return o;
}

json to_json(const MapData& map) {
  json o{{"messageId", kMapDataMessageId}, {"msgIssueRevision", static_cast<int>(map.msg_issue_revision)}};
  field(o, "timeStamp", map.time_stamp);
  auto intersections = json::array();
  for (const auto& x : map.intersections) {
    json i = reference(x.id);
    i["revision"] = static_cast<int>(x.revision);
    auto lanes = json::array();
    for (const auto& lane : x.lanes) {
      auto connects = json::array();
      for (const auto& c : lane.connects_to) {
        json to{{"lane", static_cast<int>(c.connecting_lane)}};
        field(to, "signalGroup", c.signal_group);
        connects.push_back(to);
      }
      lanes.push_back(
          json{{"laneID", static_cast<int>(lane.lane_id)}, {"ingress", lane.ingress_path}, {"connectsTo", connects}});
    }
    i["lanes"] = lanes;
    intersections.push_back(i);
  }
  o["intersections"] = intersections;
  return o;
}

json decode_to_json(const std::vector<std::uint8_t>& packet) {
  auto at = locate_message_frame(packet.data(), packet.size());
  if (!at) {
    return error(at.error().message);
  }
  auto frame = decode_message_frame(packet.data() + at.value().offset, at.value().size);
  if (!frame) {
    return error(frame.error().message);
  }
  if (frame.value().message_id == kSpatMessageId) {
    auto spat = decode_spat(frame.value().value);
    return spat ? to_json(spat.value()) : error(spat.error().message);
  }
  if (frame.value().message_id == kMapDataMessageId) {
    auto map = decode_map(frame.value().value);
    return map ? to_json(map.value()) : error(map.error().message);
  }
  return error("messageId " + std::to_string(frame.value().message_id) + " is neither SPaT (19) nor MAP (18)");
}

}  // namespace vil::j2735
