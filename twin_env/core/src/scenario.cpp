#include "vil/twin/scenario.hpp"

#include "vil/config/config_reader.hpp"

namespace vil::twin {

Scenario read_scenario(config::ConfigReader& reader) {
  Scenario sc;
  sc.name = reader.text("name");
  sc.network = reader.text("network");
  sc.demand_file = reader.text("demand");
  sc.additional_files = reader.text_list("additional");
  sc.sumo_step_s = reader.number("sumo_step_s", 0.01, 0.1);
  sc.warmup_s = reader.number("warmup_s", 0.0, 7200.0);
  sc.route_length_m = reader.number("route_length_m", 100.0, 1e5);
  auto ego = reader.section("ego");
  sc.ego.route_id = ego.text("route");
  sc.ego.type_id = ego.text("type");
  sc.ego.start_s_m = ego.number("start_s_m", 0.0, 1e5);
  sc.ego.lane = static_cast<int>(ego.integer("lane", 0, 7));
  sc.ego.speed_mps = ego.number("speed_mps", 0.0, 40.0);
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
