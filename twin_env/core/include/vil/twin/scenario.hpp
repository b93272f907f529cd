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

// The ego's route is one of: a route of the demand (`route`), a list of
// SUMO edges (`edges`), or a `from` and a `to` edge that SUMO routes
// between; the latter two are added to SUMO as `kEgoRouteId`.
struct EgoStart {
  std::string route_id = "ego_route";
  std::vector<std::string> edges;
  std::string from_edge, to_edge;
  std::string type_id = "ego";
  double start_s_m = 20.0;
  int lane = 0;
  double speed_mps = 10.0;
};

constexpr const char* kEgoRouteId = "vil_ego_route";

// One scenario file (deploy/scenarios/*.yaml): which SUMO network and
// demand, how long traffic settles before the ego enters, the ego's start
// and trip, and the intersections on its route.
struct Scenario {
  std::string name;
  // Either a SUMO network file (.net.xml or .net.xml.gz), with the demand
  // and additional files named by path, each relative to the scenario
  // file's folder or absolute; or a folder of plain XML under
  // deploy/scenarios that netconvert builds at build time, holding the
  // demand and additional files.
  std::string network;
  std::string demand_file;
  std::vector<std::string> additional_files;
  std::string dir;  // the scenario file's folder
  double sumo_step_s = 0.1;
  double warmup_s = 0.0;
  double route_length_m = 1000.0;  // the ego's trip along the route from s = 0
  EgoStart ego;
  // Optional: the lights given a SPaT name or marked "actual"; the twin
  // finds every other light along the route itself (named by its SUMO id).
  std::vector<ScenarioIntersection> intersections;

  bool network_is_file() const;
};

// Reads a scenario from its YAML document (keys validated, errors collected in the reader).
Scenario read_scenario(config::ConfigReader& reader);

}  // namespace vil::twin
