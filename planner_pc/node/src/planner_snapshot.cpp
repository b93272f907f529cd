#include "planner_snapshot.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <utility>

namespace vil::planner_node {

using vil::config::ConfigReader;

namespace {

constexpr std::pair<vp::LightPhase, const char*> kPhaseNames[] = {{vp::LightPhase::kRed, "RED"},
                                                                  {vp::LightPhase::kYellow, "YELLOW"},
                                                                  {vp::LightPhase::kGreen, "GREEN"},
                                                                  {vp::LightPhase::kUnknown, "UNKNOWN"}};
constexpr std::pair<vp::TurnSignal, const char*> kTurnSignalNames[] = {{vp::TurnSignal::kNone, "none"},
                                                                       {vp::TurnSignal::kLeft, "left"},
                                                                       {vp::TurnSignal::kRight, "right"},
                                                                       {vp::TurnSignal::kHazard, "hazard"}};

template <class E, std::size_t N>
std::set<std::string> names_of(const std::pair<E, const char*> (&table)[N]) {
  std::set<std::string> names;
  for (const auto& [value, name] : table) names.insert(name);
  return names;
}

template <class E, std::size_t N>
E value_of(const std::pair<E, const char*> (&table)[N], const std::string& name) {
  for (const auto& [value, text] : table) {
    if (name == text) return value;
  }
  return table[0].first;
}

template <class E, std::size_t N>
const char* name_of(const std::pair<E, const char*> (&table)[N], E value) {
  for (const auto& [v, text] : table) {
    if (v == value) return text;
  }
  return table[0].second;
}

vp::LightPhase read_phase(ConfigReader& r) {
  return value_of(kPhaseNames, r.choice("phase", names_of(kPhaseNames)));
}

void read_ego(ConfigReader r, int lane_count, vp::EgoObservation& ego) {
  ego.s_m = r.number("s_m", -1e6, 1e6);
  ego.speed_mps = r.number("speed_mps", 0.0, 60.0);
  ego.e_y_m = r.number("e_y_m", -10.0, 10.0);
  ego.e_psi_rad = r.number("e_psi_rad", -1.6, 1.6);
  ego.lane_index = static_cast<int>(r.integer("lane_index", 0, lane_count - 1));
  ego.torque_nm = r.number("torque_nm", -1e4, 1e4);
  ego.curvature_1pm = r.number("curvature_1pm", -1.0, 1.0);
}

vp::ObservedVehicle read_vehicle(ConfigReader& v, int lane_count) {
  vp::ObservedVehicle out;
  out.lane_index = static_cast<int>(v.integer("lane_index", 0, lane_count - 1));
  out.s_m = v.number("s_m", -1e6, 1e6);
  out.lateral_offset_m = v.number("lateral_offset_m", -5.0, 5.0);
  out.speed_mps = v.number("speed_mps", 0.0, 60.0);
  out.length_m = v.number("length_m", 1.0, 30.0);
  out.width_m = v.number("width_m", 0.5, 4.0);
  if (v.has("accel_mps2")) out.accel_mps2 = v.number("accel_mps2", -15.0, 15.0);
  if (v.has("turn_signal")) {
    out.turn_signal = value_of(kTurnSignalNames, v.choice("turn_signal", names_of(kTurnSignalNames)));
  }
  return out;
}

vp::ObservedSignal read_signal(ConfigReader& s, int lane_count) {
  vp::ObservedSignal out;
  out.stop_line_s_m = s.number("stop_line_s_m", -1e6, 1e6);
  for (const auto lane : s.integer_list("lanes", 0, lane_count - 1)) out.lane_indices.push_back(static_cast<int>(lane));
  out.phase = read_phase(s);
  out.remaining_s = s.number("remaining_s", 0.0, 600.0);
  if (s.has("green_elapsed_s")) out.green_elapsed_s = s.number("green_elapsed_s", 0.0, 600.0);
  if (s.has("next_phases")) {
    for (auto& n : s.section_list("next_phases")) {
      out.next_phases.push_back({read_phase(n), n.number("duration_s", 0.0, 600.0)});
    }
  }
  return out;
}

// The shortest text that reads back as the same double.
std::string exact(double x) {
  return fmt::format("{}", x);
}

void emit_ego(YAML::Emitter& e, const vp::EgoObservation& ego) {
  e << YAML::Key << "ego" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "s_m" << YAML::Value << exact(ego.s_m) << YAML::Key << "speed_mps" << YAML::Value
    << exact(ego.speed_mps);
  e << YAML::Key << "e_y_m" << YAML::Value << exact(ego.e_y_m) << YAML::Key << "e_psi_rad" << YAML::Value
    << exact(ego.e_psi_rad);
  e << YAML::Key << "lane_index" << YAML::Value << ego.lane_index;
  e << YAML::Key << "torque_nm" << YAML::Value << exact(ego.torque_nm);
  e << YAML::Key << "curvature_1pm" << YAML::Value << exact(ego.curvature_1pm) << YAML::EndMap;
}

void emit_vehicle(YAML::Emitter& e, const vp::ObservedVehicle& v) {
  e << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "lane_index" << YAML::Value << v.lane_index << YAML::Key << "s_m" << YAML::Value << exact(v.s_m);
  e << YAML::Key << "lateral_offset_m" << YAML::Value << exact(v.lateral_offset_m);
  e << YAML::Key << "speed_mps" << YAML::Value << exact(v.speed_mps) << YAML::Key << "length_m" << YAML::Value
    << exact(v.length_m);
  e << YAML::Key << "width_m" << YAML::Value << exact(v.width_m) << YAML::Key << "accel_mps2" << YAML::Value
    << exact(v.accel_mps2);
  e << YAML::Key << "turn_signal" << YAML::Value << name_of(kTurnSignalNames, v.turn_signal) << YAML::EndMap;
}

void emit_signal(YAML::Emitter& e, const vp::ObservedSignal& s) {
  e << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "stop_line_s_m" << YAML::Value << exact(s.stop_line_s_m);
  e << YAML::Key << "lanes" << YAML::Value << YAML::Flow << s.lane_indices;
  e << YAML::Key << "phase" << YAML::Value << name_of(kPhaseNames, s.phase);
  e << YAML::Key << "remaining_s" << YAML::Value << exact(s.remaining_s);
  if (s.green_elapsed_s) e << YAML::Key << "green_elapsed_s" << YAML::Value << exact(*s.green_elapsed_s);
  if (!s.next_phases.empty()) {
    e << YAML::Key << "next_phases" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& n : s.next_phases) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "phase" << YAML::Value << name_of(kPhaseNames, n.phase)
        << YAML::Key << "duration_s" << YAML::Value << exact(n.duration_s) << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}

}  // namespace

void read_road(ConfigReader r, vp::RoadGeometry& road) {
  road.lane_count = static_cast<int>(r.integer("lane_count", 1, kMaxLaneCount));
  road.lane_width_m = r.number("lane_width_m", 2.5, 5.0);
  road.speed_limit_mps = r.number("speed_limit_mps", 1.0, 40.0);
}

core::Result<PlannerSnapshot> read_planner_snapshot(const std::string& path) {
  auto file = ConfigReader::from_file(path);
  if (!file) return file.error();
  ConfigReader& r = file.value();
  PlannerSnapshot snap;
  snap.inputs.time_s = r.number("time_s", 0.0, 1e7);
  if (r.has("curve_speed_cap_mps")) snap.inputs.curve_speed_cap_mps = r.number("curve_speed_cap_mps", 0.0, 100.0);
  if (r.has("lanes_ahead")) snap.inputs.lanes_ahead = static_cast<int>(r.integer("lanes_ahead", 0, kMaxLaneCount));
  snap.strategy = vp::parse_strategy(r.choice("strategy", vp::strategy_name_set())).value_or(vp::Strategy::kProposed);
  if (r.has("road")) {
    snap.road.emplace();
    read_road(r.section("road"), *snap.road);
  }
  const int lanes = snap.road ? snap.road->lane_count : kMaxLaneCount;
  read_ego(r.section("ego"), lanes, snap.inputs.ego);
  for (auto& v : r.section_list("vehicles")) snap.inputs.vehicles.push_back(read_vehicle(v, lanes));
  for (auto& s : r.section_list("signals")) snap.inputs.signals.push_back(read_signal(s, lanes));
  if (auto ok = r.finish(); !ok) return ok.error();
  return snap;
}

std::string planner_snapshot_yaml(const PlannerSnapshot& snapshot, const std::string& origin) {
  YAML::Emitter e;
  e << YAML::Comment(origin) << YAML::BeginMap;
  e << YAML::Key << "time_s" << YAML::Value << exact(snapshot.inputs.time_s);
  e << YAML::Key << "strategy" << YAML::Value << vp::to_string(snapshot.strategy);
  if (std::isfinite(snapshot.inputs.curve_speed_cap_mps)) {
    e << YAML::Key << "curve_speed_cap_mps" << YAML::Value << exact(snapshot.inputs.curve_speed_cap_mps);
  }
  if (snapshot.inputs.lanes_ahead <= kMaxLaneCount) {
    e << YAML::Key << "lanes_ahead" << YAML::Value << snapshot.inputs.lanes_ahead;
  }
  if (snapshot.road) {
    e << YAML::Key << "road" << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "lane_count" << YAML::Value << snapshot.road->lane_count;
    e << YAML::Key << "lane_width_m" << YAML::Value << exact(snapshot.road->lane_width_m);
    e << YAML::Key << "speed_limit_mps" << YAML::Value << exact(snapshot.road->speed_limit_mps) << YAML::EndMap;
  }
  emit_ego(e, snapshot.inputs.ego);
  e << YAML::Key << "vehicles" << YAML::Value << YAML::BeginSeq;
  for (const auto& v : snapshot.inputs.vehicles) emit_vehicle(e, v);
  e << YAML::EndSeq << YAML::Key << "signals" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : snapshot.inputs.signals) emit_signal(e, s);
  e << YAML::EndSeq << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace vil::planner_node
