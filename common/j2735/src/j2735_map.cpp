// MapData: the lane/connection model to and from asn1c's structures.
#include <ConnectsToList.h>
#include <IntersectionGeometry.h>
#include <IntersectionGeometryList.h>
#include <MapData.h>
#include <NodeXY.h>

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

bool MapConnection::operator==(const MapConnection& o) const {
  return std::tie(connecting_lane, maneuver, remote_intersection, signal_group, user_class, connection_id) ==
         std::tie(o.connecting_lane, o.maneuver, o.remote_intersection, o.signal_group, o.user_class, o.connection_id);
}
bool MapLane::operator==(const MapLane& o) const {
  return std::tie(lane_id, name, ingress_approach, egress_approach, ingress_path, egress_path, shared_with, maneuvers,
                  nodes, connects_to) == std::tie(o.lane_id, o.name, o.ingress_approach, o.egress_approach,
                                                  o.ingress_path, o.egress_path, o.shared_with, o.maneuvers, o.nodes,
                                                  o.connects_to);
}
bool MapIntersection::operator==(const MapIntersection& o) const {
  return std::tie(name, id, revision, ref_lat_1e7deg, ref_lon_1e7deg, ref_elevation_dm, lane_width_cm, lanes) ==
         std::tie(o.name, o.id, o.revision, o.ref_lat_1e7deg, o.ref_lon_1e7deg, o.ref_elevation_dm, o.lane_width_cm,
                  o.lanes);
}
bool MapData::operator==(const MapData& o) const {
  return std::tie(time_stamp, msg_issue_revision, intersections) ==
         std::tie(o.time_stamp, o.msg_issue_revision, o.intersections);
}

namespace {

constexpr int kManeuverBits = 12;

AllowedManeuvers_t* opt_maneuvers(const std::optional<std::uint16_t>& m) {
  if (!m) {
    return nullptr;
  }
  auto* a = alloc<AllowedManeuvers_t>();
  detail::set_bits(*a, *m, kManeuverBits);
  return a;
}

std::optional<std::uint16_t> from_maneuvers(const AllowedManeuvers_t* a) {
  if (a == nullptr) {
    return std::nullopt;
  }
  return detail::from_bits(*a);
}

// The smallest J2735 node offset that holds (x, y), in centimetres.
void node_to_asn(const MapNode& n, NodeOffsetPointXY_t& a) {
  const auto fits = [&](int bits) {
    const std::int32_t lim = 1 << (bits - 1);
    return n.x_cm >= -lim && n.x_cm < lim && n.y_cm >= -lim && n.y_cm < lim;
  };
  if (fits(10)) {
    a.present = NodeOffsetPointXY_PR_node_XY1;
    a.choice.node_XY1 = {n.x_cm, n.y_cm, {}};
  } else if (fits(11)) {
    a.present = NodeOffsetPointXY_PR_node_XY2;
    a.choice.node_XY2 = {n.x_cm, n.y_cm, {}};
  } else if (fits(12)) {
    a.present = NodeOffsetPointXY_PR_node_XY3;
    a.choice.node_XY3 = {n.x_cm, n.y_cm, {}};
  } else if (fits(13)) {
    a.present = NodeOffsetPointXY_PR_node_XY4;
    a.choice.node_XY4 = {n.x_cm, n.y_cm, {}};
  } else if (fits(14)) {
    a.present = NodeOffsetPointXY_PR_node_XY5;
    a.choice.node_XY5 = {n.x_cm, n.y_cm, {}};
  } else {
    a.present = NodeOffsetPointXY_PR_node_XY6;
    a.choice.node_XY6 = {n.x_cm, n.y_cm, {}};  // out of range values fail the constraint check
  }
}

std::optional<MapNode> node_from_asn(const NodeOffsetPointXY_t& a) {
  const auto xy = [](long x, long y) { return MapNode{static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)}; };
  switch (a.present) {
    case NodeOffsetPointXY_PR_node_XY1: return xy(a.choice.node_XY1.x, a.choice.node_XY1.y);
    case NodeOffsetPointXY_PR_node_XY2: return xy(a.choice.node_XY2.x, a.choice.node_XY2.y);
    case NodeOffsetPointXY_PR_node_XY3: return xy(a.choice.node_XY3.x, a.choice.node_XY3.y);
    case NodeOffsetPointXY_PR_node_XY4: return xy(a.choice.node_XY4.x, a.choice.node_XY4.y);
    case NodeOffsetPointXY_PR_node_XY5: return xy(a.choice.node_XY5.x, a.choice.node_XY5.y);
    case NodeOffsetPointXY_PR_node_XY6: return xy(a.choice.node_XY6.x, a.choice.node_XY6.y);
    default: return std::nullopt;  // absolute lat/lon or regional nodes carry no XY offset
  }
}

Connection_t* to_asn(const MapConnection& c) {
  auto* a = alloc<Connection_t>();
  a->connectingLane.lane = c.connecting_lane;
  a->connectingLane.maneuver = opt_maneuvers(c.maneuver);
  if (c.remote_intersection) {
    a->remoteIntersection = alloc<IntersectionReferenceID_t>();
    detail::reference_to_asn(*c.remote_intersection, *a->remoteIntersection);
  }
  a->signalGroup = opt_value<SignalGroupID_t>(c.signal_group);
  a->userClass = opt_value<RestrictionClassID_t>(c.user_class);
  a->connectionID = opt_value<LaneConnectionID_t>(c.connection_id);
  return a;
}

GenericLane_t* to_asn(const MapLane& l) {
  auto* a = alloc<GenericLane_t>();
  a->laneID = l.lane_id;
  a->name = opt_string(l.name);
  a->ingressApproach = opt_value<ApproachID_t>(l.ingress_approach);
  a->egressApproach = opt_value<ApproachID_t>(l.egress_approach);
  const auto direction = static_cast<std::uint16_t>((l.ingress_path ? 2 : 0) | (l.egress_path ? 1 : 0));
  detail::set_bits(a->laneAttributes.directionalUse, direction, 2);
  detail::set_bits(a->laneAttributes.sharedWith, l.shared_with, 10);
  a->laneAttributes.laneType.present = LaneTypeAttributes_PR_vehicle;
  detail::set_bits(a->laneAttributes.laneType.choice.vehicle, 0, 8);
  a->maneuvers = opt_maneuvers(l.maneuvers);
  a->nodeList.present = NodeListXY_PR_nodes;
  for (const auto& n : l.nodes) {
    auto* node = alloc<NodeXY_t>();
    node_to_asn(n, node->delta);
    add(a->nodeList.choice.nodes.list, node);
  }
  if (!l.connects_to.empty()) {
    a->connectsTo = alloc<ConnectsToList>();
    for (const auto& c : l.connects_to) {
      add(a->connectsTo->list, to_asn(c));
    }
  }
  return a;
}

IntersectionGeometry_t* to_asn(const MapIntersection& x) {
  auto* a = alloc<IntersectionGeometry_t>();
  a->name = opt_string(x.name);
  detail::reference_to_asn(x.id, a->id);
  a->revision = x.revision;
  a->refPoint.lat = x.ref_lat_1e7deg;
  a->refPoint.Long = x.ref_lon_1e7deg;
  a->refPoint.elevation = opt_value<Elevation_t>(x.ref_elevation_dm);
  a->laneWidth = opt_value<LaneWidth_t>(x.lane_width_cm);
  for (const auto& l : x.lanes) {
    add(a->laneSet.list, to_asn(l));
  }
  return a;
}

MapConnection from_asn(const Connection_t& a) {
  MapConnection c;
  c.connecting_lane = static_cast<std::uint8_t>(a.connectingLane.lane);
  c.maneuver = from_maneuvers(a.connectingLane.maneuver);
  if (a.remoteIntersection != nullptr) {
    c.remote_intersection = detail::reference_from_asn(*a.remoteIntersection);
  }
  c.signal_group = from_opt<std::uint8_t>(a.signalGroup);
  c.user_class = from_opt<std::uint8_t>(a.userClass);
  c.connection_id = from_opt<std::uint8_t>(a.connectionID);
  return c;
}

MapLane from_asn(const GenericLane_t& a) {
  MapLane l;
  l.lane_id = static_cast<std::uint8_t>(a.laneID);
  l.name = from_string(a.name);
  l.ingress_approach = from_opt<std::uint8_t>(a.ingressApproach);
  l.egress_approach = from_opt<std::uint8_t>(a.egressApproach);
  const auto direction = detail::from_bits(a.laneAttributes.directionalUse);
  l.ingress_path = (direction & 2) != 0;
  l.egress_path = (direction & 1) != 0;
  l.shared_with = detail::from_bits(a.laneAttributes.sharedWith);
  l.maneuvers = from_maneuvers(a.maneuvers);
  if (a.nodeList.present == NodeListXY_PR_nodes) {
    const auto& nodes = a.nodeList.choice.nodes.list;
    for (int i = 0; i < nodes.count; ++i) {
      if (auto n = node_from_asn(nodes.array[i]->delta)) {
        l.nodes.push_back(*n);
      }
    }
  }
  if (a.connectsTo != nullptr) {
    for (int i = 0; i < a.connectsTo->list.count; ++i) {
      l.connects_to.push_back(from_asn(*a.connectsTo->list.array[i]));
    }
  }
  return l;
}

MapIntersection from_asn(const IntersectionGeometry_t& a) {
  MapIntersection x;
  x.name = from_string(a.name);
  x.id = detail::reference_from_asn(a.id);
  x.revision = static_cast<std::uint8_t>(a.revision);
  x.ref_lat_1e7deg = static_cast<std::int32_t>(a.refPoint.lat);
  x.ref_lon_1e7deg = static_cast<std::int32_t>(a.refPoint.Long);
  x.ref_elevation_dm = from_opt<std::int32_t>(a.refPoint.elevation);
  x.lane_width_cm = from_opt<std::uint16_t>(a.laneWidth);
  for (int i = 0; i < a.laneSet.list.count; ++i) {
    x.lanes.push_back(from_asn(*a.laneSet.list.array[i]));
  }
  return x;
}

}  // namespace

core::Result<MapData> decode_map(const std::vector<std::uint8_t>& uper) {
  detail::AsnOwned<MapData_t> a(asn_DEF_MapData);
  try {
    if (auto ok = detail::decode_uper(asn_DEF_MapData, a, uper.data(), uper.size(), detail::Check::kNone); !ok) {
      return ok.error();
    }
    MapData map;
    map.time_stamp = from_opt<std::uint32_t>(a->timeStamp);
    map.msg_issue_revision = static_cast<std::uint8_t>(a->msgIssueRevision);
    if (a->intersections != nullptr) {
      for (int i = 0; i < a->intersections->list.count; ++i) {
        map.intersections.push_back(from_asn(*a->intersections->list.array[i]));
      }
    }
    return map;
  } catch (const std::bad_alloc&) {
    return core::make_error("MapData: out of memory while decoding");
  }
}

core::Result<std::vector<std::uint8_t>> encode_map(const MapData& map) {
  detail::AsnOwned<MapData_t> a(asn_DEF_MapData);
  try {
    *a.out() = alloc<MapData_t>();
    a->timeStamp = opt_value<MinuteOfTheYear_t>(map.time_stamp);
    a->msgIssueRevision = map.msg_issue_revision;
    if (!map.intersections.empty()) {
      a->intersections = alloc<IntersectionGeometryList>();
      for (const auto& x : map.intersections) {
        add(a->intersections->list, to_asn(x));
      }
    }
    return detail::encode_uper(asn_DEF_MapData, a.get());
  } catch (const std::bad_alloc&) {
    return core::make_error("MapData: out of memory while encoding");
  }
}

}  // namespace vil::j2735
