#pragma once

// SAE J2735 SPaT and MAP in UPER: a plain C++ model of the messages and the
// codec over the C that asn1c generates from asn/J2735-SPAT-MAP.asn. Field
// names follow J2735; an absent OPTIONAL field is an empty std::optional (or
// an empty list where J2735 has a SIZE(1..n) list).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vil/core/result.hpp"

namespace vil::j2735 {

constexpr int kMapDataMessageId = 18;
constexpr int kSpatMessageId = 19;

// MovementPhaseState: the state of one signal group's movement.
enum class MovementPhase : std::uint8_t {
  kUnavailable = 0,
  kDark = 1,
  kStopThenProceed = 2,
  kStopAndRemain = 3,
  kPreMovement = 4,
  kPermissiveMovementAllowed = 5,
  kProtectedMovementAllowed = 6,
  kPermissiveClearance = 7,
  kProtectedClearance = 8,
  kCautionConflictingTraffic = 9,
};
const char* to_string(MovementPhase phase);  // the J2735 name, e.g. "stop-And-Remain"

// A regional extension: its region id and the value's UPER encoding, kept
// as opaque bytes (no region's content is defined by this project).
struct RegionalExtension {
  std::uint8_t region_id = 0;
  std::vector<std::uint8_t> value;
  bool operator==(const RegionalExtension& o) const { return region_id == o.region_id && value == o.value; }
};

// Times are TimeMark: tenths of a second within the UTC hour, 0..36000, and
// 36001 for "unknown" (see time_mark.hpp).
struct TimeChangeDetails {
  std::optional<std::uint16_t> start_time;
  std::uint16_t min_end_time = 0;
  std::optional<std::uint16_t> max_end_time;
  std::optional<std::uint16_t> likely_time;
  std::optional<std::uint8_t> confidence;  // TimeIntervalConfidence 0..15
  std::optional<std::uint16_t> next_time;
  bool operator==(const TimeChangeDetails& o) const;
};

struct AdvisorySpeed {
  std::uint8_t type = 0;                          // AdvisorySpeedType: none, greenwave, ecoDrive, transit
  std::optional<std::uint16_t> speed;             // SpeedAdvice, 0.1 m/s, 0..500
  std::optional<std::uint8_t> confidence;         // SpeedConfidence 0..7
  std::optional<std::uint16_t> distance;          // ZoneLength, m, 0..10000
  std::optional<std::uint8_t> restriction_class;  // `class`
  std::vector<RegionalExtension> regional;
  bool operator==(const AdvisorySpeed& o) const;
};

struct ConnectionManeuverAssist {
  std::uint8_t connection_id = 0;
  std::optional<std::uint16_t> queue_length;  // m
  std::optional<std::uint16_t> available_storage_length;
  std::optional<bool> wait_on_stop;
  std::optional<bool> ped_bicycle_detect;
  std::vector<RegionalExtension> regional;
  bool operator==(const ConnectionManeuverAssist& o) const;
};

struct MovementEvent {
  MovementPhase event_state = MovementPhase::kUnavailable;
  std::optional<TimeChangeDetails> timing;
  std::vector<AdvisorySpeed> speeds;
  std::vector<RegionalExtension> regional;
  bool operator==(const MovementEvent& o) const;
};

struct MovementState {
  std::optional<std::string> movement_name;
  std::uint8_t signal_group = 0;
  std::vector<MovementEvent> state_time_speed;  // the current event first, then predicted ones
  std::vector<ConnectionManeuverAssist> maneuver_assist_list;
  std::vector<RegionalExtension> regional;
  bool operator==(const MovementState& o) const;
};

struct IntersectionReference {
  std::optional<std::uint16_t> region;
  std::uint16_t id = 0;
  bool operator==(const IntersectionReference& o) const { return region == o.region && id == o.id; }
};

struct IntersectionState {
  std::optional<std::string> name;
  IntersectionReference id;
  std::uint8_t revision = 0;                // MsgCount 0..127
  std::uint16_t status = 0;                 // IntersectionStatusObject: bit 0 (manualControlIsEnabled) is the MSB
  std::optional<std::uint32_t> moy;         // MinuteOfTheYear 0..527040
  std::optional<std::uint16_t> time_stamp;  // DSecond: milliseconds within the minute
  std::vector<std::uint8_t> enabled_lanes;
  std::vector<MovementState> states;
  std::vector<ConnectionManeuverAssist> maneuver_assist_list;
  std::vector<RegionalExtension> regional;
  bool operator==(const IntersectionState& o) const;
};

struct Spat {
  std::optional<std::uint32_t> time_stamp;  // MinuteOfTheYear
  std::optional<std::string> name;
  std::vector<IntersectionState> intersections;
  std::vector<RegionalExtension> regional;
  bool operator==(const Spat& o) const;
};

// MAP: what maps an intersection's lanes to its signal groups. Decoding
// reads every MAP (all of MapData is declared in the ASN.1 module); the
// model keeps the intersection geometry's lanes, their node lists in
// centimetre offsets, and their connections.
struct MapConnection {
  std::uint8_t connecting_lane = 0;
  std::optional<std::uint16_t> maneuver;  // AllowedManeuvers, 12 bits, bit 0 (straight) is the MSB
  std::optional<IntersectionReference> remote_intersection;
  std::optional<std::uint8_t> signal_group;
  std::optional<std::uint8_t> user_class;
  std::optional<std::uint8_t> connection_id;
  bool operator==(const MapConnection& o) const;
};

struct MapNode {
  std::int32_t x_cm = 0, y_cm = 0;  // offset from the previous node (the reference point for the first)
  bool operator==(const MapNode& o) const { return x_cm == o.x_cm && y_cm == o.y_cm; }
};

struct MapLane {
  std::uint8_t lane_id = 0;
  std::optional<std::string> name;
  std::optional<std::uint8_t> ingress_approach, egress_approach;
  bool ingress_path = false, egress_path = false;  // LaneDirection
  std::uint16_t shared_with = 0;                   // LaneSharing, 10 bits
  std::optional<std::uint16_t> maneuvers;          // AllowedManeuvers
  // Node offsets when the lane has an XY node list; empty for a computed lane.
  std::vector<MapNode> nodes;
  std::vector<MapConnection> connects_to;
  bool operator==(const MapLane& o) const;
};

struct MapIntersection {
  std::optional<std::string> name;
  IntersectionReference id;
  std::uint8_t revision = 0;
  std::int32_t ref_lat_1e7deg = 0, ref_lon_1e7deg = 0;
  std::optional<std::int32_t> ref_elevation_dm;
  std::optional<std::uint16_t> lane_width_cm;
  std::vector<MapLane> lanes;
  bool operator==(const MapIntersection& o) const;
};

struct MapData {
  std::optional<std::uint32_t> time_stamp;
  std::uint8_t msg_issue_revision = 0;
  std::vector<MapIntersection> intersections;
  bool operator==(const MapData& o) const;
};

// MessageFrame: the message id and the UPER encoding of the message it carries.
struct MessageFrame {
  int message_id = 0;
  std::vector<std::uint8_t> value;
};

core::Result<MessageFrame> decode_message_frame(const std::uint8_t* data, std::size_t size);
core::Result<std::vector<std::uint8_t>> encode_message_frame(const MessageFrame& frame);

core::Result<Spat> decode_spat(const std::vector<std::uint8_t>& uper);
core::Result<std::vector<std::uint8_t>> encode_spat(const Spat& spat);  // checks every constraint first
core::Result<MapData> decode_map(const std::vector<std::uint8_t>& uper);
core::Result<std::vector<std::uint8_t>> encode_map(const MapData& map);

// A complete MessageFrame carrying `spat` / `map`.
core::Result<std::vector<std::uint8_t>> encode_spat_frame(const Spat& spat);
core::Result<std::vector<std::uint8_t>> encode_map_frame(const MapData& map);

}  // namespace vil::j2735
