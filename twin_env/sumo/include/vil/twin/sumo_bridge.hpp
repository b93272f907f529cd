#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vil/core/result.hpp"
#include "vil/twin/ego_insertion.hpp"
#include "vil/twin/reference_line.hpp"
#include "vil/twin/signal_programme.hpp"

namespace vil::twin {

// How to reach SUMO. libsumo runs it in this process (the default);
// libtraci either starts `binary` (sumo or sumo-gui) and connects to it, or,
// with a port and no binary, connects to a SUMO an operator already started
// with --remote-port (the operator then gives it the scenario's files).
struct SumoLaunch {
  std::string backend = "libsumo";  // libsumo | libtraci
  std::string binary;               // libtraci only: "sumo", "sumo-gui", or empty to connect
  std::string host = "localhost";
  int port = 0;                   // libtraci: 0 picks a free port when starting `binary`
  std::vector<std::string> args;  // SUMO options (-n, -r, --seed ...)
};

struct SumoVehicle {
  std::string id;
  std::string lane_id;
  double x_m = 0.0, y_m = 0.0, angle_deg = 0.0;
  double speed_mps = 0.0, accel_mps2 = 0.0, decel_mps2 = 0.0;
  double length_m = 0.0, width_m = 0.0;
  int signals = 0;  // SUMO's signal bits (bit 0 right blinker, bit 1 left blinker)
};

struct SumoCollision {
  std::string collider, victim, type, lane_id;
  double collider_speed_mps = 0.0, victim_speed_mps = 0.0, position_m = 0.0;
};

struct SumoLink {
  std::string from_lane;
  std::string to_lane;
};

// A lane's connection to a lane of the next edge, through the junction's
// internal lane `via_lane` (empty in a network built without them).
struct SumoLaneLink {
  std::string to_lane;
  std::string via_lane;
};

// The project's one door to SUMO: every call is a value-returning wrapper
// around libsumo/libtraci, whose exceptions stop here.
class SumoBridge {
 public:
  virtual ~SumoBridge() = default;
  virtual core::Status step() = 0;
  virtual double time_s() = 0;
  virtual double step_length_s() = 0;

  virtual core::Status add_vehicle(const std::string& id, const std::string& route_id, const std::string& type_id,
                                   int lane_index, double position_m, double speed_mps) = 0;
  // Places a vehicle SUMO must not drive itself (the ego) at a pose; SUMO traffic reacts to it.
  virtual core::Status move_to_xy(const std::string& id, int lane_index, double x_m, double y_m, double angle_deg) = 0;
  // Places a vehicle at a position along a lane of its route, from where it
  // drives `speed_mps` through the next step (the pose is the lane's, centred).
  virtual core::Status move_on_lane(const std::string& id, const std::string& lane_id, double position_m,
                                    double speed_mps) = 0;
  // Gives a vehicle's speed back to SUMO after move_on_lane.
  virtual core::Status release_speed(const std::string& id) = 0;
  virtual core::Status release_from_sumo(const std::string& id) = 0;  // speed and lane changes by the caller only
  virtual core::Status remove_vehicle(const std::string& id) = 0;
  // Vehicles within range of `id` (not `id` itself), written into `out`.
  virtual core::Status subscribe_around(const std::string& id, double range_m) = 0;
  virtual core::Status vehicles_around(const std::string& id, std::vector<SumoVehicle>& out) = 0;
  // Every vehicle on a lane now, front bumper along the lane.
  virtual core::Status lane_occupants(const std::string& lane_id, std::vector<LaneOccupant>& out) = 0;

  virtual core::Result<std::vector<double>> lane_shape_xy(const std::string& lane_id) = 0;  // x0,y0,x1,y1,...
  virtual core::Result<std::vector<std::string>> route_edges(const std::string& route_id) = 0;
  virtual core::Status add_route(const std::string& route_id, const std::vector<std::string>& edges) = 0;
  // The edges of SUMO's fastest route from one edge to another (empty: none).
  virtual core::Result<std::vector<std::string>> find_route(const std::string& from_edge,
                                                            const std::string& to_edge) = 0;
  virtual core::Result<int> lane_count(const std::string& edge_id) = 0;
  virtual core::Result<double> lane_width_m(const std::string& lane_id) = 0;
  // Its length as SUMO's vehicles drive it (a network may set it apart from its shape's).
  virtual core::Result<double> lane_length_m(const std::string& lane_id) = 0;
  virtual core::Result<std::vector<SumoLaneLink>> lane_links(const std::string& lane_id) = 0;
  // A point of the plane in longitude (x) and latitude (y), degrees, by the
  // network's projection; a network without one returns the point itself.
  virtual core::Result<Point2> plane_to_lon_lat(Point2 xy) = 0;

  virtual core::Result<std::vector<std::string>> traffic_lights() = 0;
  virtual core::Result<std::vector<ProgrammePhase>> programme(const std::string& tls_id) = 0;
  // Per link index, the lanes the link joins.
  virtual core::Result<std::vector<SumoLink>> controlled_links(const std::string& tls_id) = 0;
  virtual core::Result<int> phase_index(const std::string& tls_id) = 0;
  virtual core::Result<double> next_switch_s(const std::string& tls_id) = 0;
  virtual core::Result<std::string> link_states(const std::string& tls_id) = 0;
  // Puts a light at a phase with `time_left_s` to go; its programme continues from there.
  virtual core::Status set_programme_position(const std::string& tls_id, int phase_index, double time_left_s) = 0;

  // Collisions SUMO detected in the last step (an overlap is reported again every step it lasts).
  virtual core::Result<std::vector<SumoCollision>> collisions() = 0;
  virtual void close() = 0;
};

core::Result<std::unique_ptr<SumoBridge>> open_sumo(const SumoLaunch& launch);

}  // namespace vil::twin
