#include "vil/twin/corridor_world.hpp"

#include <cmath>

#include "vil/config/config_reader.hpp"

namespace vil::twin {

namespace {

FixedTimeSignal read_signal(config::ConfigReader& r, int lane_count) {
  FixedTimeSignal s;
  s.intersection_id = r.text("id");
  s.signal_group = static_cast<int>(r.integer("signal_group", 1, 255));
  s.stop_line_s_m = r.number("stop_line_s_m", 0.0, 1e5);
  s.green_s = r.number("green_s", 1.0, 600.0);
  s.yellow_s = r.number("yellow_s", 0.0, 10.0);
  s.red_s = r.number("red_s", 1.0, 600.0);
  s.offset_s = r.number("offset_s", -600.0, 600.0);
  for (int lane = 0; lane < lane_count; ++lane) {
    s.lane_indices.push_back(lane);
  }
  return s;
}

}  // namespace

Scenario read_scenario(config::ConfigReader& reader) {
  Scenario sc;
  sc.name = reader.text("name");
  sc.route_length_m = reader.number("route_length_m", 100.0, 1e5);
  sc.lane_count = static_cast<int>(reader.integer("lane_count", 1, 6));
  sc.lane_width_m = reader.number("lane_width_m", 2.5, 5.0);
  sc.speed_limit_mps = reader.number("speed_limit_mps", 1.0, 40.0);
  auto ego = reader.section("ego");
  sc.ego_start_s_m = ego.number("start_s_m", 0.0, 1e5);
  sc.ego_lane = static_cast<int>(ego.integer("lane", 0, sc.lane_count - 1));
  sc.ego_speed_mps = ego.number("speed_mps", 0.0, 40.0);
  auto traffic = reader.section("traffic");
  sc.vehicles_per_lane = static_cast<int>(traffic.integer("vehicles_per_lane", 0, 100));
  sc.traffic_speed_min_mps = traffic.number("speed_min_mps", 0.0, 40.0);
  sc.traffic_speed_max_mps = traffic.number("speed_max_mps", 0.0, 40.0);
  for (auto& signal : reader.section_list("signals")) {
    sc.signals.push_back(read_signal(signal, sc.lane_count));
  }
  return sc;
}

CorridorWorld::CorridorWorld(Scenario scenario, std::uint64_t seed) : scenario_(std::move(scenario)) {
  ego_.id = "ego";
  ego_.lane_index = scenario_.ego_lane;
  ego_.s_m = scenario_.ego_start_s_m;
  ego_.speed_mps = scenario_.ego_speed_mps;
  std::mt19937_64 rng(seed);
  // Speeds and spacing drawn from the raw generator (not a distribution object,
  // whose algorithm is library-specific), so a seed means the same traffic everywhere.
  const auto unit = [&rng] { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); };
  const double spacing = scenario_.route_length_m / std::max(1, scenario_.vehicles_per_lane);
  for (int lane = 0; lane < scenario_.lane_count; ++lane) {
    for (int i = 0; i < scenario_.vehicles_per_lane; ++i) {
      VehicleState v;
      v.id = "veh_" + std::to_string(lane) + "_" + std::to_string(i);
      v.lane_index = lane;
      v.s_m = (static_cast<double>(i) + 0.2 + 0.6 * unit()) * spacing;
      v.speed_mps = scenario_.traffic_speed_min_mps +
                    (scenario_.traffic_speed_max_mps - scenario_.traffic_speed_min_mps) * unit();
      traffic_.push_back(v);
    }
  }
}

void CorridorWorld::step(double dt_s) {
  time_s_ += dt_s;
  if (!ego_external_) {
    ego_.s_m = std::fmod(ego_.s_m + ego_.speed_mps * dt_s, scenario_.route_length_m);
  }
  for (auto& v : traffic_) {
    const double before = v.s_m;
    v.s_m = std::fmod(v.s_m + v.speed_mps * dt_s, scenario_.route_length_m);
    // Traffic does not drive through the ego: a follower in its lane is held
    // a jam gap behind it (the placeholder world has no car-following model).
    constexpr double kHoldGapM = 8.0;
    if (v.lane_index == ego_.lane_index && before <= ego_.s_m - kHoldGapM + 1e-9 && v.s_m > ego_.s_m - kHoldGapM) {
      v.s_m = ego_.s_m - kHoldGapM;
    }
  }
}

void CorridorWorld::vehicles_near_ego(double range_m, std::vector<const VehicleState*>& out) const {
  out.clear();
  for (const auto& v : traffic_) {
    if (std::fabs(v.s_m - ego_.s_m) <= range_m) {
      out.push_back(&v);
    }
  }
}

}  // namespace vil::twin
