#include "vil/twin/sumo_world.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace vil::twin {

namespace {

constexpr double kMaxHeadingErrorRad = 1.05;  // 60 degrees: beyond this a vehicle is crossing or turning off
constexpr double kLaneOffsetToleranceM = 0.3;
// The Gaussian width that smooths the route's curvature over its shape points.
constexpr double kCurvatureSmoothingM = 5.0;
// A junction's path from one edge to the next: its internal lanes, and an internal junction between them.
constexpr int kMaxInternalLanes = 4;
constexpr double kShortLaneMarginM = 1.0;
constexpr double kGeoAnchorSpacingM = 10.0;

struct LaneRef {
  std::string edge;
  int index = -1;
};

LaneRef split_lane_id(const std::string& lane_id) {
  const auto cut = lane_id.rfind('_');
  if (cut == std::string::npos || cut + 1 >= lane_id.size()) {
    return {};
  }
  try {
    return {lane_id.substr(0, cut), std::stoi(lane_id.substr(cut + 1))};
  } catch (const std::exception&) {
    return {};
  }
}

template <class T>
core::Status take(core::Result<T> r, T& into) {
  if (!r) {
    return r.error();
  }
  into = std::move(r.value());
  return core::Ok{};
}

}  // namespace

TurnSignal turn_signal_from_sumo_bits(int signals) {
  const bool right = (signals & 1) != 0;   // VEH_SIGNAL_BLINKER_RIGHT
  const bool left = (signals & 2) != 0;    // VEH_SIGNAL_BLINKER_LEFT
  const bool hazard = (signals & 4) != 0;  // VEH_SIGNAL_BLINKER_EMERGENCY
  if (hazard || (left && right)) return TurnSignal::kHazard;
  return left ? TurnSignal::kLeft : (right ? TurnSignal::kRight : TurnSignal::kNone);
}

SumoInputFiles sumo_input_files(const Scenario& sc, const std::string& scenario_dir, const std::string& network_dir) {
  if (sc.network_is_file()) {
    const auto at = [&](const std::string& f) {
      const std::filesystem::path p(f);
      return (p.is_absolute() ? p : std::filesystem::path(sc.dir) / p).lexically_normal().string();
    };
    SumoInputFiles files{at(sc.network), at(sc.demand_file), {}};
    for (const auto& f : sc.additional_files) files.additional.push_back(at(f));
    return files;
  }
  const std::string inputs = scenario_dir + "/" + sc.network + "/";
  SumoInputFiles files{network_dir + "/" + sc.network + "/corridor.net.xml", inputs + sc.demand_file, {}};
  for (const auto& f : sc.additional_files) files.additional.push_back(inputs + f);
  return files;
}

core::Status check_sumo_inputs(const Scenario& sc, const std::string& scenario_dir, const std::string& network_dir) {
  const SumoInputFiles files = sumo_input_files(sc, scenario_dir, network_dir);
  const auto missing = [](const std::string& path) {
    std::error_code ec;
    return !std::filesystem::is_regular_file(path, ec);
  };
  if (missing(files.network)) {
    return core::make_error(sc.network_is_file()
                                ? "network: no file " + files.network
                                : "network: '" + sc.network + "' has no built network " + files.network +
                                      " (a folder of deploy/scenarios, built by netconvert at build time, or a "
                                      "SUMO network file, .net.xml or .net.xml.gz)");
  }
  if (missing(files.demand)) {
    return core::make_error("demand: no file " + files.demand);
  }
  for (std::size_t k = 0; k < files.additional.size(); ++k) {
    if (missing(files.additional[k])) {
      return core::make_error("additional[" + std::to_string(k) + "]: no file " + files.additional[k]);
    }
  }
  return core::Ok{};
}

std::vector<std::string> sumo_options(const Scenario& sc, const TrafficDraw& traffic, const std::string& scenario_dir,
                                      const std::string& network_dir) {
  const SumoInputFiles files = sumo_input_files(sc, scenario_dir, network_dir);
  std::string additional;
  for (const auto& f : files.additional) {
    additional += (additional.empty() ? "" : ",") + f;
  }
  std::vector<std::string> args{"--net-file",
                                files.network,
                                "--route-files",
                                files.demand,
                                "--step-length",
                                std::to_string(sc.sumo_step_s),
                                "--seed",
                                std::to_string(traffic.seed),
                                "--time-to-teleport",
                                "-1",
                                "--collision.action",
                                "warn",
                                "--collision.check-junctions",
                                "true",
                                "--no-step-log",
                                "true",
                                "--no-warnings",
                                "true",
                                "--xml-validation",
                                "never"};
  if (!additional.empty()) {
    args.insert(args.end(), {"--additional-files", additional});
  }
  if (traffic.demand_scale != 1.0) {
    args.insert(args.end(), {"--scale", std::to_string(traffic.demand_scale)});
  }
  return args;
}

SumoWorld::SumoWorld(const Scenario& scenario, std::unique_ptr<SumoBridge> sumo, const SumoWorldOptions& options)
    : scenario_(scenario), sumo_(std::move(sumo)), options_(options) {}

core::Result<std::unique_ptr<SumoWorld>> SumoWorld::start(const Scenario& scenario, std::unique_ptr<SumoBridge> sumo,
                                                          const SumoWorldOptions& options) {
  std::unique_ptr<SumoWorld> world(new SumoWorld(scenario, std::move(sumo), options));
  world->step_s_ = world->sumo_->step_length_s();
  for (auto stage : {&SumoWorld::resolve_route, &SumoWorld::resolve_signals, &SumoWorld::warm_up_and_insert_ego}) {
    if (auto ok = ((*world).*stage)(); !ok) {
      return ok.error();
    }
  }
  return world;
}

core::Status SumoWorld::check(const Scenario& scenario, std::unique_ptr<SumoBridge> sumo) {
  SumoWorld world(scenario, std::move(sumo), {});
  for (auto stage : {&SumoWorld::resolve_route, &SumoWorld::resolve_signals}) {
    if (auto ok = (world.*stage)(); !ok) {
      return ok;
    }
  }
  return core::Ok{};
}

// A route the scenario names by its edges (or its ends) is added to SUMO:
// every edge known, each leading into the next.
core::Status SumoWorld::add_ego_route() {
  const auto& ego = scenario_.ego;
  std::vector<std::string> edges = ego.edges;
  if (edges.empty()) {
    for (const auto& [key, edge] : {std::pair{"ego.from", ego.from_edge}, std::pair{"ego.to", ego.to_edge}}) {
      if (!sumo_->lane_count(edge)) {
        return core::make_error(std::string(key) + ": no edge '" + edge + "' in the network");
      }
    }
    if (auto ok = take(sumo_->find_route(ego.from_edge, ego.to_edge), edges); !ok) {
      return ok;
    }
    if (edges.empty()) {
      return core::make_error("ego.from, ego.to: SUMO finds no route from edge '" + ego.from_edge + "' to edge '" +
                              ego.to_edge + "'");
    }
  }
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!sumo_->lane_count(edges[i])) {
      return core::make_error("ego.edges[" + std::to_string(i) + "]: no edge '" + edges[i] + "' in the network");
    }
    if (i > 0) {
      if (auto ok = check_edges_connect(edges[i - 1], edges[i], i); !ok) {
        return ok;
      }
    }
  }
  return sumo_->add_route(ego.route_id, edges);
}

core::Status SumoWorld::check_edges_connect(const std::string& from, const std::string& to, std::size_t index) {
  int lanes = 0;
  if (auto ok = take(sumo_->lane_count(from), lanes); !ok) {
    return ok;
  }
  for (int lane = 0; lane < lanes; ++lane) {
    std::vector<SumoLaneLink> links;
    if (auto ok = take(sumo_->lane_links(from + "_" + std::to_string(lane)), links); !ok) {
      return ok;
    }
    for (const auto& l : links) {
      if (l.to_lane.compare(0, to.size() + 1, to + "_") == 0) return core::Ok{};
    }
  }
  return core::make_error("ego.edges[" + std::to_string(index) + "]: edge '" + from + "' does not lead into edge '" +
                          to + "' (no lane of it connects): the route leaves the network there");
}

core::Status SumoWorld::resolve_route() {
  if (scenario_.ego.route_id == kEgoRouteId) {
    if (auto ok = add_ego_route(); !ok) {
      return ok;
    }
  }
  if (auto ok = take(sumo_->route_edges(scenario_.ego.route_id), route_edges_); !ok) {
    return ok;
  }
  if (route_edges_.empty()) {
    return core::make_error("ego.route: route '" + scenario_.ego.route_id + "' has no edges");
  }
  int lanes = 0;
  if (auto ok = take(sumo_->lane_count(route_edges_.front()), lanes); !ok) {
    return ok;
  }
  double width = 0.0;
  if (auto ok = take(sumo_->lane_width_m(route_edges_.front() + "_0"), width); !ok) {
    return ok;
  }
  if (scenario_.ego.lane >= lanes) {
    return core::make_error("ego.lane: " + std::to_string(scenario_.ego.lane) + " but the route has " +
                            std::to_string(lanes) + " lanes");
  }
  std::vector<Point2> centre;
  if (auto ok = trace_lane0(centre); !ok) {
    return ok;
  }
  auto line = ReferenceLine::from_points(centre, kCurvatureSmoothingM);
  if (!line) {
    return core::make_error("ego.route: route '" + scenario_.ego.route_id + "': " + line.error().message);
  }
  int most_lanes = lanes;
  for (const auto& edge : route_edges_) {
    int n = 0;
    if (auto ok = take(sumo_->lane_count(edge), n); !ok) {
      return ok;
    }
    most_lanes = std::max(most_lanes, n);
  }
  frame_ = RouteFrame{std::move(line.value()), width, most_lanes, scenario_.route_length_m};
  if (auto ok = check_lane_offsets(); !ok) {
    return ok;
  }
  if (auto ok = place_route_lanes(); !ok) {
    return ok;
  }
  return resolve_geodesy();
}

// Lane k of each edge of the route that has one and, between two edges,
// the junction's internal lanes from one lane k to the next. Lane 0 must go
// through: the frame is built on it.
core::Status SumoWorld::lane_chain(int k, std::vector<std::string>& chain) {
  chain.clear();
  for (std::size_t i = 0; i < route_edges_.size(); ++i) {
    int n = 0;
    if (auto ok = take(sumo_->lane_count(route_edges_[i]), n); !ok) {
      return ok;
    }
    if (k >= n) {
      continue;
    }
    const std::string lane = route_edges_[i] + "_" + std::to_string(k);
    chain.push_back(lane);
    if (i + 1 == route_edges_.size()) {
      break;
    }
    const std::string next = route_edges_[i + 1] + "_" + std::to_string(k);
    std::vector<SumoLaneLink> links;
    if (auto ok = take(sumo_->lane_links(lane), links); !ok) {
      return ok;
    }
    const auto link = std::find_if(links.begin(), links.end(), [&](const auto& l) { return l.to_lane == next; });
    if (link == links.end()) {
      if (k > 0) continue;
      return core::make_error("ego.route: route '" + scenario_.ego.route_id + "': lane 0 of edge '" + route_edges_[i] +
                              "' does not lead into lane 0 of edge '" + route_edges_[i + 1] +
                              "' (the route frame follows the rightmost lane; lanes added or dropped on its "
                              "right are not supported)");
    }
    std::string via = link->via_lane;
    for (int hop = 0; !via.empty() && via.front() == ':' && hop < kMaxInternalLanes; ++hop) {
      chain.push_back(via);
      if (auto ok = take(sumo_->lane_links(via), links); !ok) {
        return ok;
      }
      via = links.empty() ? std::string{}
                          : (links.front().via_lane.empty() ? links.front().to_lane : links.front().via_lane);
    }
  }
  return core::Ok{};
}

core::Status SumoWorld::trace_lane0(std::vector<Point2>& centre) {
  std::vector<std::string> chain;
  if (auto ok = lane_chain(0, chain); !ok) {
    return ok;
  }
  for (const auto& lane : chain) {
    std::vector<double> xy;
    if (auto ok = take(sumo_->lane_shape_xy(lane), xy); !ok) {
      return ok;
    }
    for (std::size_t k = 0; k + 1 < xy.size(); k += 2) centre.push_back({xy[k], xy[k + 1]});
  }
  return core::Ok{};
}

// Each route lane's pieces placed on the frame: where its SUMO lanes begin and end.
core::Status SumoWorld::place_route_lanes() {
  route_lanes_.assign(static_cast<std::size_t>(frame_.lane_count), {});
  for (int k = 0; k < frame_.lane_count; ++k) {
    std::vector<std::string> chain;
    if (auto ok = lane_chain(k, chain); !ok) {
      return ok;
    }
    for (const auto& lane : chain) {
      std::vector<double> xy;
      double length_m = 0.0;
      if (auto ok = take(sumo_->lane_shape_xy(lane), xy); !ok) {
        return ok;
      }
      if (auto ok = take(sumo_->lane_length_m(lane), length_m); !ok) {
        return ok;
      }
      const double begin_m = frame_.lane0_centre.project({xy[0], xy[1]}).s_m;
      const double end_m = frame_.lane0_centre.project({xy[xy.size() - 2], xy.back()}).s_m;
      route_lanes_[static_cast<std::size_t>(k)].push_back({lane, begin_m, end_m, length_m});
      route_lane_ids_.insert(lane);
    }
  }
  return core::Ok{};
}

// The frame puts lane k at k lane widths left of lane 0: every lane of the
// route must lie there.
core::Status SumoWorld::check_lane_offsets() {
  for (const auto& edge : route_edges_) {
    int n = 0;
    if (auto ok = take(sumo_->lane_count(edge), n); !ok) {
      return ok;
    }
    for (int lane = 0; lane < std::min(n, frame_.lane_count); ++lane) {
      std::vector<double> xy;
      const std::string id = edge + "_" + std::to_string(lane);
      if (auto ok = take(sumo_->lane_shape_xy(id), xy); !ok) {
        return ok;
      }
      const double expected_m = lane * frame_.lane_width_m;
      for (std::size_t k = 0; k + 1 < xy.size(); k += 2) {
        const double d_m = frame_.lane0_centre.project({xy[k], xy[k + 1]}).d_m;
        if (std::fabs(d_m - expected_m) > kLaneOffsetToleranceM) {
          return core::make_error("network '" + scenario_.network + "': lane " + id + " lies " + std::to_string(d_m) +
                                  " m left of the route's lane 0, expected " + std::to_string(expected_m) +
                                  " m (the route frame needs lanes of one width)");
        }
      }
    }
  }
  return core::Ok{};
}

// The links of a light that go from one edge of the route into the next.
std::vector<std::size_t> SumoWorld::links_along_route(const std::vector<SumoLink>& links) const {
  std::vector<std::size_t> along;
  for (std::size_t k = 0; k < links.size(); ++k) {
    const LaneRef from = split_lane_id(links[k].from_lane);
    const LaneRef to = split_lane_id(links[k].to_lane);
    const auto at = std::find(route_edges_.begin(), route_edges_.end(), from.edge);
    if (at != route_edges_.end() && std::next(at) != route_edges_.end() && *std::next(at) == to.edge) {
      along.push_back(k);
    }
  }
  return along;
}

// The scenario's intersections, then every other light that controls a
// movement along the route, named by its SUMO id.
core::Status SumoWorld::find_route_lights() {
  intersections_ = scenario_.intersections;
  std::vector<std::string> lights;
  if (auto ok = take(sumo_->traffic_lights(), lights); !ok) {
    return ok;
  }
  for (const auto& tls : lights) {
    const bool listed = std::any_of(intersections_.begin(), intersections_.end(),
                                    [&](const ScenarioIntersection& x) { return x.tls_id == tls; });
    if (listed) continue;
    std::vector<SumoLink> links;
    if (auto ok = take(sumo_->controlled_links(tls), links); !ok) {
      return ok;
    }
    if (!links_along_route(links).empty()) intersections_.push_back({tls, tls, false});
  }
  return core::Ok{};
}

core::Status SumoWorld::resolve_signals() {
  if (auto ok = find_route_lights(); !ok) {
    return ok;
  }
  for (const auto& x : intersections_) {
    std::vector<SumoLink> links;
    std::vector<ProgrammePhase> phases;
    if (auto ok = take(sumo_->controlled_links(x.tls_id), links); !ok) {
      return core::make_error("intersections: " + x.id + ": " + ok.error().message);
    }
    if (auto ok = take(sumo_->programme(x.tls_id), phases); !ok) {
      return ok;
    }
    std::vector<LaneLink> through;
    double stop_line_s = 0.0;
    for (const std::size_t k : links_along_route(links)) {
      through.push_back({split_lane_id(links[k].from_lane).index, static_cast<int>(k)});
      std::vector<double> shape;
      if (auto ok = take(sumo_->lane_shape_xy(links[k].from_lane), shape); !ok) {
        return ok;
      }
      stop_line_s = frame_.lane0_centre.project({shape[shape.size() - 2], shape.back()}).s_m;
    }
    if (through.empty()) {
      return core::make_error("intersections: " + x.id + ": traffic light '" + x.tls_id +
                              "' controls no through movement of route '" + scenario_.ego.route_id + "'");
    }
    for (auto& group : group_through_links(phases, through)) {
      RouteSignal s;
      s.intersection = &x;
      s.group = std::move(group);
      s.programme = phases;
      s.stop_line_s_m = stop_line_s;
      signals_.push_back(std::move(s));
    }
  }
  std::stable_sort(signals_.begin(), signals_.end(),
                   [](const RouteSignal& a, const RouteSignal& b) { return a.stop_line_s_m < b.stop_line_s_m; });
  return core::Ok{};
}

core::Status SumoWorld::warm_up_and_insert_ego() {
  if (options_.on_warm_up) options_.on_warm_up();
  while (sumo_->time_s() + 0.5 * step_s_ < scenario_.warmup_s) {
    if (auto ok = sumo_->step(); !ok) {
      return ok;
    }
    if (options_.stop_requested && options_.stop_requested()) {
      return core::make_error("stopped during the SUMO warm-up");
    }
  }
  if (auto ok = wait_for_entry_gap(); !ok) {
    return ok;
  }
  entry_sumo_s_ = sumo_->time_s();
  const auto& ego = scenario_.ego;
  const double front_s = ego.start_s_m + 0.5 * options_.ego_length_m;
  if (auto ok = sumo_->add_vehicle(options_.ego_id, ego.route_id, ego.type_id, ego.lane, front_s, ego.speed_mps); !ok) {
    return ok;
  }
  if (auto ok = sumo_->release_from_sumo(options_.ego_id); !ok) {
    return ok;
  }
  set_ego_pose(ego.start_s_m, (ego.lane + 0.5) * frame_.lane_width_m, 0.0);
  ego_placed_s_m_ = ego_front_s_m_;  // where add_vehicle put it: no distance to drive in the first step
  if (auto ok = step(); !ok) {
    return ok;
  }
  return sumo_->subscribe_around(options_.ego_id, options_.vehicle_range_m);
}

core::Status SumoWorld::wait_for_entry_gap() {
  const auto& ego = scenario_.ego;
  const std::string lane_id = route_edges_.front() + "_" + std::to_string(ego.lane);
  const double front_s = ego.start_s_m + 0.5 * options_.ego_length_m;
  const double give_up_s = sumo_->time_s() + options_.entry_wait_max_s;
  for (;;) {
    if (auto ok = sumo_->lane_occupants(lane_id, entry_lane_); !ok) {
      return ok;
    }
    const auto block =
        ego_insertion_block(entry_lane_, front_s, options_.ego_length_m, ego.speed_mps, options_.entry_gap);
    if (!block) {
      return core::Ok{};
    }
    if (sumo_->time_s() >= give_up_s) {
      return core::make_error(
          "no gap for the ego to enter lane '" + lane_id + "' at s = " + std::to_string(ego.start_s_m) + " m within " +
          std::to_string(options_.entry_wait_max_s) + " s after the warm-up: '" + block->vehicle_id + "' leaves " +
          std::to_string(block->gap_m) + " m of the " + std::to_string(block->needed_m) + " m needed");
    }
    if (auto ok = sumo_->step(); !ok) {
      return ok;
    }
    if (options_.stop_requested && options_.stop_requested()) {
      return core::make_error("stopped while waiting for a gap to insert the ego");
    }
  }
}

void SumoWorld::set_ego_pose(double s_m, double y_route_m, double heading_rad) {
  const double half = 0.5 * options_.ego_length_m;
  ego_pose_ =
      to_sumo(frame_, s_m + half * std::cos(heading_rad), y_route_m + half * std::sin(heading_rad), heading_rad);
  ego_front_s_m_ = s_m + half * std::cos(heading_rad);
  ego_lane_ = std::clamp(static_cast<int>(std::floor(y_route_m / frame_.lane_width_m)), 0, frame_.lane_count - 1);
  if (s_m >= scenario_.route_length_m && !ego_finished_) {
    ego_finished_ = true;
    (void)sumo_->remove_vehicle(options_.ego_id);
  }
}

std::vector<RouteStation> SumoWorld::route_stations(double spacing_m) const {
  std::vector<RouteStation> out;
  const auto& line = frame_.lane0_centre;
  const auto n = static_cast<std::size_t>(std::floor(line.length_m() / spacing_m)) + 1;
  for (std::size_t k = 0; k < n; ++k) {
    RouteStation st;
    st.s_m = static_cast<double>(k) * spacing_m;
    st.curvature_1pm = line.curvature_1pm(st.s_m);
    st.heading_rad = line.heading_rad(st.s_m);
    while (st.lane_count < frame_.lane_count && piece_at(st.lane_count, st.s_m) != nullptr) ++st.lane_count;
    out.push_back(st);
  }
  return out;
}

// Anchors along lane 0's centre, each with the projection's Jacobian from
// the points a metre east and north of it in the plane. A network without
// a projection hands back plane coordinates: 1 km apart in "longitude".
core::Status SumoWorld::resolve_geodesy() {
  Point2 far;
  if (auto ok = take(sumo_->plane_to_lon_lat({1000.0, 0.0}), far); !ok) {
    return ok;
  }
  Point2 origin;
  if (auto ok = take(sumo_->plane_to_lon_lat({0.0, 0.0}), origin); !ok) {
    return ok;
  }
  if (std::fabs(far.x_m - origin.x_m) > 1.0) {
    return core::Ok{};
  }
  std::vector<GeoAnchor> anchors;
  const auto& line = frame_.lane0_centre;
  for (double s = 0.0; s <= line.length_m() + kGeoAnchorSpacingM; s += kGeoAnchorSpacingM) {
    const Point2 xy = line.to_xy(std::min(s, line.length_m()), 0.0);
    Point2 at, east, north;
    for (auto [p, out] : {std::pair{xy, &at}, std::pair{Point2{xy.x_m + 1.0, xy.y_m}, &east},
                          std::pair{Point2{xy.x_m, xy.y_m + 1.0}, &north}}) {
      if (auto ok = take(sumo_->plane_to_lon_lat(p), *out); !ok) {
        return ok;
      }
    }
    const LatLon geo{at.y_m, at.x_m};
    const Point2 de = local_east_north_m(geo, {east.y_m, east.x_m});
    const Point2 dn = local_east_north_m(geo, {north.y_m, north.x_m});
    anchors.push_back({xy, geo, de.x_m, dn.x_m, de.y_m, dn.y_m});
  }
  auto g = RouteGeodesy::from_anchors(std::move(anchors));
  if (!g) {
    return core::make_error("network '" + scenario_.network + "': " + g.error().message);
  }
  geodesy_ = std::move(g.value());
  return core::Ok{};
}

// The piece of route lane `lane` at s, or nothing where that lane is not.
const RoutePiece* SumoWorld::piece_at(int lane, double s_m) const {
  for (const auto& p : route_lanes_[static_cast<std::size_t>(lane)]) {
    if (s_m >= p.begin_m && s_m <= p.end_m) return &p;
  }
  return nullptr;
}

// SUMO 1.15's moveToXY corrupts a vehicle's record of the lanes its back
// still covers when it spans lanes shorter than itself (Via Andrea Costa:
// 0.2 to 5 m edges and junction lanes in a row), and SUMO then fails an
// assertion. There the ego is put on its lane with moveTo instead, and
// driven through the step at the speed that brings it to its pose.
bool SumoWorld::among_short_lanes(int lane, double front_s_m) const {
  const double reach_m = options_.ego_length_m + kShortLaneMarginM;
  for (const auto& p : route_lanes_[static_cast<std::size_t>(lane)]) {
    const bool near = p.end_m >= front_s_m - reach_m && p.begin_m <= front_s_m + kShortLaneMarginM;
    if (near && p.length_m < reach_m) return true;
  }
  return false;
}

core::Status SumoWorld::place_ego() {
  const RoutePiece* piece = piece_at(ego_lane_, ego_front_s_m_);
  const bool on_lane = piece != nullptr && among_short_lanes(ego_lane_, ego_front_s_m_);
  if (!on_lane) {
    if (ego_on_lane_) {
      ego_on_lane_ = false;
      if (auto ok = sumo_->release_speed(options_.ego_id); !ok) {
        return ok;
      }
    }
    return sumo_->move_to_xy(options_.ego_id, ego_lane_, ego_pose_.x_m, ego_pose_.y_m, ego_pose_.angle_deg);
  }
  ego_on_lane_ = true;
  const double speed_mps = std::max(0.0, (ego_front_s_m_ - ego_placed_s_m_) / step_s_);
  const double span_m = std::max(piece->end_m - piece->begin_m, 1e-6);
  const double along_m = (ego_front_s_m_ - piece->begin_m) * piece->length_m / span_m;
  return sumo_->move_on_lane(options_.ego_id, piece->lane_id, std::max(0.0, along_m - speed_mps * step_s_), speed_mps);
}

core::Status SumoWorld::step() {
  if (!ego_finished_) {
    if (auto ok = place_ego(); !ok) {
      return ok;
    }
    ego_placed_s_m_ = ego_front_s_m_;
  }
  if (auto ok = sumo_->step(); !ok) {
    return ok;
  }
  ++counters_.steps;
  sumo_time_s_ = sumo_->time_s();
  time_s_ = sumo_time_s_ - entry_sumo_s_;
  for (auto stage : {&SumoWorld::count_collisions, &SumoWorld::refresh_vehicles, &SumoWorld::refresh_signals}) {
    if (auto ok = (this->*stage)(); !ok) {
      return ok;
    }
  }
  return core::Ok{};
}

core::Status SumoWorld::count_collisions() {
  std::vector<SumoCollision> now;
  if (auto ok = take(sumo_->collisions(), now); !ok) {
    return ok;
  }
  for (const auto& c : now) {
    const bool known = std::any_of(collision_log_.begin(), collision_log_.end(), [&](const auto& seen) {
      return seen.second.collider == c.collider && seen.second.victim == c.victim;
    });
    if (known) {
      continue;
    }
    collision_log_.emplace_back(time_s_, c);
    ++counters_.collisions;
    counters_.ego_collisions += c.collider == options_.ego_id || c.victim == options_.ego_id ? 1 : 0;
  }
  return core::Ok{};
}

core::Status SumoWorld::refresh_vehicles() {
  vehicles_.clear();
  if (ego_finished_) {
    return core::Ok{};
  }
  if (auto ok = sumo_->vehicles_around(options_.ego_id, around_); !ok) {
    return ok;
  }
  for (const auto& v : around_) {
    if (v.accel_mps2 < -(v.decel_mps2 + 0.1)) {
      ++counters_.emergency_braking;
    }
    auto front = corridor_pose(frame_, {v.x_m, v.y_m, v.angle_deg}, kMaxHeadingErrorRad);
    // On a lane of the route it is on the corridor whatever its heading
    // against the smoothed road's (in a tight junction turn they part).
    if (!front && route_lane_ids_.count(v.lane_id) > 0) {
      front = to_route(frame_, {v.x_m, v.y_m, v.angle_deg});
    }
    if (!front) {
      continue;
    }
    const double half = 0.5 * v.length_m;
    const double heading = map_heading_rad(frame_, front->s_m, front->heading_rad);
    SumoPose centre{v.x_m - half * std::cos(heading), v.y_m - half * std::sin(heading), v.angle_deg};
    const RoutePose r = to_route(frame_, centre);
    WorldVehicle w;
    w.id = v.id;
    w.lane_index = r.lane_index;
    w.s_m = r.s_m;
    w.lateral_offset_m = r.lateral_offset_m;
    w.heading_rad = r.heading_rad;
    w.speed_mps = v.speed_mps;
    w.accel_mps2 = v.accel_mps2;
    w.length_m = v.length_m;
    w.width_m = v.width_m;
    w.turn_signal = turn_signal_from_sumo_bits(v.signals);
    w.x_m = centre.x_m;
    w.y_m = centre.y_m;
    vehicles_.push_back(std::move(w));
  }
  // Subscription results come in id order; sort by s so that consumers see the road order.
  std::sort(vehicles_.begin(), vehicles_.end(),
            [](const WorldVehicle& a, const WorldVehicle& b) { return a.s_m != b.s_m ? a.s_m < b.s_m : a.id < b.id; });
  return core::Ok{};
}

core::Status SumoWorld::refresh_signals() {
  for (auto& s : signals_) {
    int phase = 0;
    double next_switch = 0.0;
    if (auto ok = take(sumo_->phase_index(s.intersection->tls_id), phase); !ok) {
      return ok;
    }
    if (auto ok = take(sumo_->next_switch_s(s.intersection->tls_id), next_switch); !ok) {
      return ok;
    }
    auto timing = link_timing(s.programme, s.group.link_index, phase, next_switch - sumo_time_s_);
    if (!timing) {
      return core::make_error("intersection " + s.intersection->id + ": " + timing.error().message);
    }
    s.timing = timing.value();
  }
  return core::Ok{};
}

core::Status SumoWorld::follow_actual(const std::string& intersection_id, const std::vector<ReportedLink>& reported) {
  const auto it = std::find_if(signals_.begin(), signals_.end(),
                               [&](const RouteSignal& s) { return s.intersection->id == intersection_id; });
  if (it == signals_.end() || !it->intersection->actual) {
    return core::make_error("intersection '" + intersection_id + "' is not an actual intersection of the scenario");
  }
  const auto at = programme_position(it->programme, reported);
  if (!at) {
    return core::make_error("intersection '" + intersection_id +
                            "': the reported SPaT fits no position of the light's programme");
  }
  return sumo_->set_programme_position(it->intersection->tls_id, at->phase_index, at->time_left_s);
}

void SumoWorld::set_available(const std::string& intersection_id, bool available) {
  for (auto& s : signals_) {
    if (s.intersection->id == intersection_id) {
      s.available = available;
    }
  }
}

}  // namespace vil::twin
