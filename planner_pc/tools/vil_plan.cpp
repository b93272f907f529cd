// vil-plan: plans one snapshot offline, exactly as vil-planner would, and
// prints the lane decision with its explanation, the planner used, the solver
// status and time, and the trajectory as JSON. Snapshot format: docs in
// deploy/scenarios/snapshot_example.yaml.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "planner_config.hpp"

namespace {

namespace vp = vil::planner;
using vil::config::ConfigReader;

vp::LightPhase read_phase(ConfigReader& r) {
  const auto text = r.choice("phase", {"RED", "YELLOW", "GREEN", "UNKNOWN"});
  return text == "RED"      ? vp::LightPhase::kRed
         : text == "YELLOW" ? vp::LightPhase::kYellow
         : text == "GREEN"  ? vp::LightPhase::kGreen
                            : vp::LightPhase::kUnknown;
}

vp::PlannerInputs read_snapshot(ConfigReader& r, vp::PlannerCoreParams& params) {
  vp::PlannerInputs in;
  in.time_s = r.number("time_s", 0.0, 1e7);
  const auto strategy = r.choice("strategy", vp::strategy_name_set());
  params.strategy = vp::parse_strategy(strategy).value_or(vp::Strategy::kProposed);
  auto road = r.section("road");
  params.road.lane_count = static_cast<int>(road.integer("lane_count", 1, 6));
  params.road.lane_width_m = road.number("lane_width_m", 2.5, 5.0);
  params.road.speed_limit_mps = road.number("speed_limit_mps", 1.0, 40.0);
  auto ego = r.section("ego");
  in.ego.s_m = ego.number("s_m", -1e6, 1e6);
  in.ego.speed_mps = ego.number("speed_mps", 0.0, 60.0);
  in.ego.e_y_m = ego.number("e_y_m", -10.0, 10.0);
  in.ego.e_psi_rad = ego.number("e_psi_rad", -1.6, 1.6);
  in.ego.lane_index = static_cast<int>(ego.integer("lane_index", 0, params.road.lane_count - 1));
  in.ego.torque_nm = ego.number("torque_nm", -1e4, 1e4);
  in.ego.curvature_1pm = ego.number("curvature_1pm", -1.0, 1.0);
  for (auto& v : r.section_list("vehicles")) {
    in.vehicles.push_back({static_cast<int>(v.integer("lane_index", 0, params.road.lane_count - 1)),
                           v.number("s_m", -1e6, 1e6), v.number("lateral_offset_m", -5.0, 5.0),
                           v.number("speed_mps", 0.0, 60.0), v.number("length_m", 1.0, 30.0),
                           v.number("width_m", 0.5, 4.0)});
    if (v.has("accel_mps2")) {
      in.vehicles.back().accel_mps2 = v.number("accel_mps2", -15.0, 15.0);
    }
    if (v.has("turn_signal")) {
      const auto signal = v.choice("turn_signal", {"none", "left", "right", "hazard"});
      in.vehicles.back().turn_signal = signal == "left"     ? vp::TurnSignal::kLeft
                                       : signal == "right"  ? vp::TurnSignal::kRight
                                       : signal == "hazard" ? vp::TurnSignal::kHazard
                                                            : vp::TurnSignal::kNone;
    }
  }
  for (auto& s : r.section_list("signals")) {
    vp::ObservedSignal sig;
    sig.stop_line_s_m = s.number("stop_line_s_m", -1e6, 1e6);
    for (const auto& lane : s.text_list("lanes")) {
      sig.lane_indices.push_back(std::atoi(lane.c_str()));
    }
    sig.phase = read_phase(s);
    sig.remaining_s = s.number("remaining_s", 0.0, 600.0);
    if (s.has("green_elapsed_s")) {
      sig.green_elapsed_s = s.number("green_elapsed_s", 0.0, 600.0);
    }
    if (s.has("next_phases")) {
      for (auto& n : s.section_list("next_phases")) {
        sig.next_phases.push_back({read_phase(n), n.number("duration_s", 0.0, 600.0)});
      }
    }
    in.signals.push_back(sig);
  }
  return in;
}

void write_output(const vp::PlannerOutput& out, double solve_ms, vp::Strategy strategy) {
  using json = nlohmann::ordered_json;
  const auto c_pass = [](vp::CPass c) { return c == vp::CPass::kPass ? "PASS" : "NONPASS"; };
  auto lanes = json::array();
  for (const auto& a : out.decision.lanes) {
    lanes.push_back(json{{"lane_index", a.lane_index},
                         {"c_pass", c_pass(a.c_pass)},
                         {"arrival_time_s", a.arrival_time_s},
                         {"arrival_case", vp::to_string(a.arrival_case)}});
  }
  auto trajectory = json::array();
  for (const auto& p : out.trajectory) {
    trajectory.push_back(json{{"t_s", p.t_s},
                              {"s_m", p.s_m},
                              {"e_y_m", p.e_y_m},
                              {"heading_rad", p.heading_rad},
                              {"curvature_1pm", p.curvature_1pm},
                              {"speed_mps", p.speed_mps},
                              {"accel_mps2", p.accel_mps2}});
  }
  const json decision{{"target_lane", out.decision.target_lane},
                      {"lane_change", out.decision.lane_change},
                      {"c_pass", c_pass(out.decision.c_pass)},
                      {"rule", vp::to_string(out.decision.rule)},
                      {"lanes", lanes}};
  const json output{{"strategy", vp::to_string(strategy)},
                    {"lane_decision", decision},
                    {"planner", vp::to_string(out.planner)},
                    {"target_lane", out.target_lane},
                    {"lane_change_failed", out.lane_change_failed},
                    {"solver_status", out.solver_status},
                    {"solver_iterations", out.solver_iterations},
                    {"solve_time_ms", solve_ms},
                    {"trajectory", trajectory}};
  std::printf("%s\n", output.dump().c_str());
}

}  // namespace

constexpr double kNoCpuLimitS = 1e6;

int main(int argc, char** argv) {
  CLI::App app{"vil-plan: plan one snapshot offline and print the decision and trajectory as JSON"};
  std::string snapshot_path;
  std::string config_path = std::string(VIL_DEPLOY_DIR) + "/config/planner.yaml";
  app.add_option("snapshot", snapshot_path, "snapshot YAML or JSON")->required();
  app.add_option("--config", config_path, "planner configuration (weights, limits)")->capture_default_str();
  bool no_cpu_limit = false;
  app.add_flag("--no-cpu-limit", no_cpu_limit,
               "solve to convergence however long it takes (the planner gives each solve 1 s of CPU): a replay on a "
               "slower machine or under the sanitizers");
  CLI11_PARSE(app, argc, argv);

  auto config_file = ConfigReader::from_file(config_path);
  if (!config_file) {
    std::fprintf(stderr, "vil-plan: %s\n", config_file.error().message.c_str());
    return 2;
  }
  config_file.value().skip("runtime");
  auto planner_section = config_file.value().section("planner");
  auto config = vil::planner_node::read_planner_config(planner_section);
  if (auto ok = config_file.value().finish(); !ok) {
    std::fprintf(stderr, "vil-plan: %s\n", ok.error().message.c_str());
    return 2;
  }
  auto snapshot = ConfigReader::from_file(snapshot_path);
  if (!snapshot) {
    std::fprintf(stderr, "vil-plan: %s\n", snapshot.error().message.c_str());
    return 2;
  }
  const auto inputs = read_snapshot(snapshot.value(), config.core);
  if (auto ok = snapshot.value().finish(); !ok) {
    std::fprintf(stderr, "vil-plan: %s\n", ok.error().message.c_str());
    return 2;
  }
  if (config.core.lane_change.confirm_plans > 1) {
    // No plan came before the snapshot's: it is planned as the one that confirms a lane change.
    std::fprintf(stderr, "vil-plan: lane_change.confirm_plans %d taken as 1 for a single snapshot\n",
                 config.core.lane_change.confirm_plans);
    config.core.lane_change.confirm_plans = 1;
  }
  if (no_cpu_limit) config.core.nlp.max_cpu_time_s = kNoCpuLimitS;
  vp::PlannerCore core(config.core);
  const auto start = std::chrono::steady_clock::now();
  const auto out = core.plan(inputs);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  write_output(out, ms, config.core.strategy);
  return out.planner == vp::PlannerUsed::kNone ? 1 : 0;
}
