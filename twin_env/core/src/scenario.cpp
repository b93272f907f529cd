#include "vil/twin/scenario.hpp"

#include <filesystem>

#include "vil/config/config_reader.hpp"

namespace vil::twin {

namespace {

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() && text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

void read_ego_route(config::ConfigReader& ego, EgoStart& out) {
  const int given =
      (ego.has("route") ? 1 : 0) + (ego.has("edges") ? 1 : 0) + (ego.has("from") || ego.has("to") ? 1 : 0);
  if (given != 1) {
    ego.refuse("route",
               "name the ego's route once: a route of the demand (route), its edges (edges), or a from "
               "and a to edge (from, to)");
    return;
  }
  if (ego.has("route")) {
    out.route_id = ego.text("route");
    return;
  }
  out.route_id = kEgoRouteId;
  if (ego.has("edges")) {
    out.edges = ego.text_list("edges");
    if (out.edges.empty()) ego.refuse("edges", "the list is empty; name the route's edges in driving order");
    return;
  }
  out.from_edge = ego.text("from");
  out.to_edge = ego.text("to");
}

}  // namespace

bool Scenario::network_is_file() const {
  return ends_with(network, ".net.xml") || ends_with(network, ".net.xml.gz");
}

Scenario read_scenario(config::ConfigReader& reader) {
  Scenario sc;
  sc.dir = std::filesystem::path(reader.origin()).parent_path().string();
  sc.name = reader.text("name");
  sc.network = reader.text("network");
  sc.demand_file = reader.text("demand");
  sc.additional_files = reader.text_list("additional");
  sc.sumo_step_s = reader.number("sumo_step_s", 0.01, 0.1);
  sc.warmup_s = reader.number("warmup_s", 0.0, 7200.0);
  sc.route_length_m = reader.number("route_length_m", 100.0, 1e5);
  auto ego = reader.section("ego");
  read_ego_route(ego, sc.ego);
  sc.ego.type_id = ego.text("type");
  sc.ego.start_s_m = ego.number("start_s_m", 0.0, 1e5);
  sc.ego.lane = static_cast<int>(ego.integer("lane", 0, 7));
  sc.ego.speed_mps = ego.number("speed_mps", 0.0, 40.0);
  if (!reader.has("intersections")) return sc;
  for (auto& i : reader.section_list("intersections")) {
    ScenarioIntersection x;
    x.id = i.text("id");
    x.tls_id = i.text("tls");
    x.actual = i.flag("actual");
    sc.intersections.push_back(std::move(x));
  }
  return sc;
}

}  // namespace vil::twin
