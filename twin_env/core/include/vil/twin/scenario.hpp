#pragma once

#include <string>
#include <vector>

namespace vil::config {
class ConfigReader;
}

namespace vil::twin {

// SUMO's --scale of a scenario's demand: below 0.05 a corridor holds a
// vehicle or two; above 3 the demand no longer enters the network and
// queues outside it.
constexpr double kMinDemandScale = 0.05;
constexpr double kMaxDemandScale = 3.0;

// A signalized intersection on the ego's route: its name in SPaT, the SUMO
// traffic light that is its controller, and whether it is an "actual" light
// that follows the DSRC feed (spat/actual) instead of its own programme.
struct ScenarioIntersection {
  std::string id;
  std::string tls_id;
  bool actual = false;
};

struct EgoStart {
  std::string route_id = "ego_route";
  std::string type_id = "ego";
  double start_s_m = 20.0;
  int lane = 0;
  double speed_mps = 10.0;
};

// One scenario file (deploy/scenarios/*.yaml): which SUMO network and
// demand, how long traffic settles before the ego enters, the ego's start
// and trip, and the intersections on its route.
struct Scenario {
  std::string name;
  std::string network;  // folder of plain XML under deploy/scenarios; netconvert builds it at build time
  std::string demand_file;
  std::vector<std::string> additional_files;
  double sumo_step_s = 0.1;
  double warmup_s = 0.0;
  double route_length_m = 1000.0;  // the ego's trip along the route from s = 0
  EgoStart ego;
  std::vector<ScenarioIntersection> intersections;
};

// Reads a scenario from its YAML document (keys validated, errors collected in the reader).
Scenario read_scenario(config::ConfigReader& reader);

}  // namespace vil::twin
