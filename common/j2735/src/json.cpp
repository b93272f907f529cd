#include "vil/j2735/json.hpp"

#include <sstream>

#include "vil/j2735/ieee1609.hpp"

namespace vil::j2735 {

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\u00";
      out += kHex[(c >> 4) & 0xf];
      out += kHex[c & 0xf];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

template <class T>
void field(std::ostringstream& o, const char* name, const std::optional<T>& v) {
  if (v) {
    o << ",\"" << name << "\":" << static_cast<long long>(*v);
  }
}

void reference(std::ostringstream& o, const IntersectionReference& r) {
  o << "\"id\":" << r.id;
  field(o, "region", r.region);
}

void event(std::ostringstream& o, const MovementEvent& e) {
  o << "{\"eventState\":" << quoted(to_string(e.event_state));
  if (e.timing) {
    field(o, "startTime", e.timing->start_time);
    o << ",\"minEndTime\":" << e.timing->min_end_time;
    field(o, "maxEndTime", e.timing->max_end_time);
    field(o, "likelyTime", e.timing->likely_time);
    field(o, "confidence", e.timing->confidence);
    field(o, "nextTime", e.timing->next_time);
  }
  o << "}";
}

}  // namespace

std::string to_json(const Spat& spat) {
  std::ostringstream o;
  o << "{\"messageId\":" << kSpatMessageId;
  field(o, "timeStamp", spat.time_stamp);
  if (spat.name) {
    o << ",\"name\":" << quoted(*spat.name);
  }
  o << ",\"intersections\":[";
  for (std::size_t i = 0; i < spat.intersections.size(); ++i) {
    const auto& x = spat.intersections[i];
    o << (i ? "," : "") << "{";
    reference(o, x.id);
    o << ",\"revision\":" << static_cast<int>(x.revision) << ",\"status\":" << x.status;
    field(o, "moy", x.moy);
    field(o, "timeStamp", x.time_stamp);
    o << ",\"states\":[";
    for (std::size_t m = 0; m < x.states.size(); ++m) {
      o << (m ? "," : "") << "{\"signalGroup\":" << static_cast<int>(x.states[m].signal_group) << ",\"events\":[";
      for (std::size_t e = 0; e < x.states[m].state_time_speed.size(); ++e) {
        o << (e ? "," : "");
        event(o, x.states[m].state_time_speed[e]);
      }
      o << "]}";
    }
    o << "]}";
  }
  o << "]}";
  return o.str();
}

std::string to_json(const MapData& map) {
  std::ostringstream o;
  o << "{\"messageId\":" << kMapDataMessageId << ",\"msgIssueRevision\":" << static_cast<int>(map.msg_issue_revision);
  field(o, "timeStamp", map.time_stamp);
  o << ",\"intersections\":[";
  for (std::size_t i = 0; i < map.intersections.size(); ++i) {
    const auto& x = map.intersections[i];
    o << (i ? "," : "") << "{";
    reference(o, x.id);
    o << ",\"revision\":" << static_cast<int>(x.revision) << ",\"lanes\":[";
    for (std::size_t l = 0; l < x.lanes.size(); ++l) {
      const auto& lane = x.lanes[l];
      o << (l ? "," : "") << "{\"laneID\":" << static_cast<int>(lane.lane_id)
        << ",\"ingress\":" << (lane.ingress_path ? "true" : "false") << ",\"connectsTo\":[";
      for (std::size_t c = 0; c < lane.connects_to.size(); ++c) {
        o << (c ? "," : "") << "{\"lane\":" << static_cast<int>(lane.connects_to[c].connecting_lane);
        field(o, "signalGroup", lane.connects_to[c].signal_group);
        o << "}";
      }
      o << "]}";
    }
    o << "]}";
  }
  o << "]}";
  return o.str();
}

std::string decode_to_json(const std::vector<std::uint8_t>& packet) {
  const auto error = [](const std::string& why) { return "{\"error\":" + quoted(why) + "}"; };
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
