#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "vil/core/result.hpp"
#include "vil/twin/signal_plan.hpp"

namespace vil::config {
class ConfigReader;
}

namespace vil::twin {

// A straight multi-lane corridor with fixed-time signals and constant-speed
// traffic. This is the twin's minimal world until the SUMO bridge (issue 4)
// replaces it; its ego cruises at a constant speed until the CAN virtual
// vehicle exists. It is deterministic for a given seed.
struct Scenario {
  std::string name;
  double route_length_m = 1000.0;
  int lane_count = 2;
  double lane_width_m = 3.5;
  double speed_limit_mps = 13.9;
  double ego_start_s_m = 0.0;
  int ego_lane = 0;
  double ego_speed_mps = 10.0;
  int vehicles_per_lane = 3;
  double traffic_speed_min_mps = 8.0;
  double traffic_speed_max_mps = 13.0;
  std::vector<FixedTimeSignal> signals;
};

// Reads a scenario from its YAML document (keys validated, errors collected in the reader).
Scenario read_scenario(config::ConfigReader& reader);

struct VehicleState {
  std::string id;
  int lane_index = 0;
  double s_m = 0.0;
  double speed_mps = 0.0;
  double length_m = 4.6;
  double width_m = 1.8;
};

class CorridorWorld {
 public:
  CorridorWorld(Scenario scenario, std::uint64_t seed);

  void step(double dt_s);
  // With a virtual vehicle driving the ego, the world takes the ego's pose from it.
  void set_ego(double s_m, int lane_index, double speed_mps) {
    ego_.s_m = s_m;
    ego_.lane_index = lane_index;
    ego_.speed_mps = speed_mps;
    ego_external_ = true;
  }
  double time_s() const { return time_s_; }
  const Scenario& scenario() const { return scenario_; }
  const VehicleState& ego() const { return ego_; }
  const std::vector<VehicleState>& traffic() const { return traffic_; }
  // Surrounding vehicles within range_m of the ego (in s), written into out (reused storage).
  void vehicles_near_ego(double range_m, std::vector<const VehicleState*>& out) const;

 private:
  Scenario scenario_;
  double time_s_ = 0.0;
  VehicleState ego_;
  bool ego_external_ = false;
  std::vector<VehicleState> traffic_;
};

}  // namespace vil::twin
