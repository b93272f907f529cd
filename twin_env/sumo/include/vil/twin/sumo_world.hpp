#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "vil/core/result.hpp"
#include "vil/twin/geodesy.hpp"
#include "vil/twin/route_frame.hpp"
#include "vil/twin/scenario.hpp"
#include "vil/twin/signal_programme.hpp"
#include "vil/twin/sumo_bridge.hpp"

namespace vil::twin {

enum class TurnSignal { kNone, kLeft, kRight, kHazard };
TurnSignal turn_signal_from_sumo_bits(int signals);

// A vehicle on the corridor near the ego, in the route frame. s_m is the
// vehicle's centre (SUMO reports the front bumper).
struct WorldVehicle {
  std::string id;
  TurnSignal turn_signal = TurnSignal::kNone;
  int lane_index = 0;
  double s_m = 0.0, lateral_offset_m = 0.0, heading_rad = 0.0;
  double speed_mps = 0.0, accel_mps2 = 0.0, length_m = 0.0, width_m = 0.0;
  double x_m = 0.0, y_m = 0.0;  // SUMO map coordinates of the centre
};

// A SUMO lane of one of the route's lanes, where it lies on the route frame.
struct RoutePiece {
  std::string lane_id;
  double begin_m = 0.0, end_m = 0.0;  // stations of its first and last shape points
  double length_m = 0.0;              // as SUMO's vehicles drive it
};

// The route at one station: its curvature and heading, and how many lanes it has there.
struct RouteStation {
  double s_m = 0.0, curvature_1pm = 0.0, heading_rad = 0.0;
  int lane_count = 0;  // lanes 0 .. lane_count - 1 exist here
};

// One signal group of an intersection on the route, with its timing now.
struct RouteSignal {
  const ScenarioIntersection* intersection = nullptr;
  ThroughSignalGroup group;
  std::vector<ProgrammePhase> programme;  // of its intersection's light
  double stop_line_s_m = 0.0;
  SignalTiming timing;
  bool available = true;
};

struct WorldCounters {
  std::uint64_t steps = 0;
  std::uint64_t collisions = 0;         // SUMO collision reports involving any vehicle
  std::uint64_t ego_collisions = 0;     // ... involving the ego
  std::uint64_t emergency_braking = 0;  // vehicle-steps near the ego braking harder than its vType decel
};

// SUMO's options for a scenario: its network, demand and additional files
// (a network file's by their paths; a network folder's built by netconvert
// into `network_dir`/<network>/corridor.net.xml, its files read from
// `scenario_dir`/<network>/), the step, the seed, the demand scale
// (SUMO's --scale: each loaded vehicle of the demand kept or dropped with
// the seed's random numbers; the ego, inserted over TraCI, is not scaled),
// and the twin's fixed choices (no teleports, collisions reported and left
// in place).
struct TrafficDraw {
  std::uint64_t seed = 1;
  double demand_scale = 1.0;
};
std::vector<std::string> sumo_options(const Scenario& scenario, const TrafficDraw& traffic,
                                      const std::string& scenario_dir, const std::string& network_dir);

// The files SUMO reads for a scenario, where sumo_options points it.
struct SumoInputFiles {
  std::string network;
  std::string demand;
  std::vector<std::string> additional;
};
SumoInputFiles sumo_input_files(const Scenario& scenario, const std::string& scenario_dir,
                                const std::string& network_dir);

// Refuses, naming the scenario's field and the path, a scenario whose
// network, demand or additional file is not there.
core::Status check_sumo_inputs(const Scenario& scenario, const std::string& scenario_dir,
                               const std::string& network_dir);

struct SumoWorldOptions {
  std::string ego_id = "ego";
  double vehicle_range_m = 150.0;
  double ego_length_m = 4.5;
  // After the warm-up the ego enters only where no traffic has to brake
  // hard for it, waiting up to entry_wait_max_s of traffic for such a gap.
  InsertionGap entry_gap;
  double entry_wait_max_s = 300.0;
  // Polled during the warm-up, which can take seconds of wall time: true stops it.
  std::function<bool()> stop_requested;
  // Called once SUMO has loaded the scenario, as the warm-up's first step begins.
  std::function<void()> on_warm_up;
};

// The SUMO digital twin of the corridor: runs the warm-up, inserts the ego
// and moves it to the virtual vehicle's pose every step (so SUMO traffic
// reacts to it), and reports the corridor traffic around the ego and the
// timing of every signal on the route.
class SumoWorld {
 public:
  static core::Result<std::unique_ptr<SumoWorld>> start(const Scenario& scenario, std::unique_ptr<SumoBridge> sumo,
                                                        const SumoWorldOptions& options);

  // What --check-config can know of a scenario without running it: its
  // route (edges known and connected, lanes where the frame puts them) and
  // its intersections' lights on that route; nothing is stepped.
  static core::Status check(const Scenario& scenario, std::unique_ptr<SumoBridge> sumo);

  // The pose the ego takes in SUMO at the next step (route frame, centre of the car).
  void set_ego_pose(double s_m, double y_route_m, double heading_rad);
  // An actual light (scenario `actual: true`) as its roadside unit reports
  // it: SUMO's light is put at the programme position that explains the
  // report, before the next step. Refused when no position does (the actual
  // light runs another plan) or the intersection is not an actual one.
  core::Status follow_actual(const std::string& intersection_id, const std::vector<ReportedLink>& reported);
  // Marks an intersection's SPaT (un)available in signals(); its light keeps its programme.
  void set_available(const std::string& intersection_id, bool available);
  // One SUMO step: ego moved, simulation advanced, vehicles and signals refreshed.
  core::Status step();

  double time_s() const { return time_s_; }                                   // since the ego entered
  double entry_wait_s() const { return entry_sumo_s_ - scenario_.warmup_s; }  // waited for a gap after the warm-up
  double step_s() const { return step_s_; }
  const RouteFrame& frame() const { return frame_; }
  const std::vector<std::vector<RoutePiece>>& route_lanes() const { return route_lanes_; }
  // The network's projection along the route; none for a network without a geo-reference.
  const std::optional<RouteGeodesy>& geodesy() const { return geodesy_; }
  // The route from s = 0 to the end of its centre line, every `spacing_m`.
  std::vector<RouteStation> route_stations(double spacing_m) const;
  const Scenario& scenario() const { return scenario_; }
  const std::vector<WorldVehicle>& vehicles() const { return vehicles_; }
  const std::vector<RouteSignal>& signals() const { return signals_; }
  // The lights on the route: the scenario's intersections and, after them, any other light found there.
  const std::vector<ScenarioIntersection>& intersections() const { return intersections_; }
  const WorldCounters& counters() const { return counters_; }
  // Every distinct collision of the run (the first report of each pair) with its twin time.
  const std::vector<std::pair<double, SumoCollision>>& collision_log() const { return collision_log_; }
  bool ego_finished() const { return ego_finished_; }
  SumoBridge& sumo() { return *sumo_; }

 private:
  SumoWorld(const Scenario& scenario, std::unique_ptr<SumoBridge> sumo, const SumoWorldOptions& options);
  core::Status resolve_route();
  core::Status add_ego_route();
  core::Status check_edges_connect(const std::string& from, const std::string& to, std::size_t index);
  core::Status lane_chain(int k, std::vector<std::string>& chain);
  core::Status trace_lane0(std::vector<Point2>& centre);
  core::Status place_route_lanes();
  core::Status resolve_geodesy();
  const RoutePiece* piece_at(int lane, double s_m) const;
  bool among_short_lanes(int lane, double front_s_m) const;
  core::Status place_ego();
  core::Status check_lane_offsets();
  core::Status resolve_signals();
  core::Status find_route_lights();
  std::vector<std::size_t> links_along_route(const std::vector<SumoLink>& links) const;
  core::Status warm_up_and_insert_ego();
  core::Status wait_for_entry_gap();
  core::Status refresh_vehicles();
  core::Status refresh_signals();
  core::Status count_collisions();

  Scenario scenario_;
  std::unique_ptr<SumoBridge> sumo_;
  SumoWorldOptions options_;
  RouteFrame frame_;
  std::vector<std::string> route_edges_;
  std::vector<RouteSignal> signals_;
  std::vector<WorldVehicle> vehicles_;
  std::vector<SumoVehicle> around_;
  WorldCounters counters_;
  std::vector<std::pair<double, SumoCollision>> collision_log_;
  double step_s_ = 0.1;
  double time_s_ = 0.0;
  double sumo_time_s_ = 0.0;
  double entry_sumo_s_ = 0.0;  // SUMO time when the ego entered: the twin's time origin
  std::vector<LaneOccupant> entry_lane_;
  SumoPose ego_pose_;
  int ego_lane_ = 0;
  double ego_front_s_m_ = 0.0;
  double ego_placed_s_m_ = 0.0;                       // where the last step put its front
  bool ego_on_lane_ = false;                          // placed with move_on_lane (among short lanes)
  std::vector<std::vector<RoutePiece>> route_lanes_;  // per route lane, in route order
  std::unordered_set<std::string> route_lane_ids_;    // every SUMO lane of route_lanes_
  std::optional<RouteGeodesy> geodesy_;
  std::vector<ScenarioIntersection> intersections_;  // the scenario's, then the lights found on the route
  bool ego_finished_ = false;
};

}  // namespace vil::twin
