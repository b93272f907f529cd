// vil-plan: plans one snapshot offline, exactly as vil-planner would, and
// prints the lane decision with its explanation, the planner used, the solver
// status and time, and the trajectory as JSON. Snapshot: planner_snapshot.hpp.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "planner_config.hpp"
#include "planner_snapshot.hpp"

namespace {

namespace vp = vil::planner;
using vil::config::ConfigReader;

// The lane indices of the snapshot at or beyond lane_count, named ("ego.lane_index 2, vehicles[3].lane_index 2").
std::string lanes_beyond(const vp::PlannerInputs& in, int lane_count) {
  std::string out;
  const auto add = [&](const std::string& key, int lane) {
    if (lane >= lane_count) out += (out.empty() ? "" : ", ") + key + " " + std::to_string(lane);
  };
  add("ego.lane_index", in.ego.lane_index);
  for (std::size_t i = 0; i < in.vehicles.size(); ++i)
    add("vehicles[" + std::to_string(i) + "].lane_index", in.vehicles[i].lane_index);
  for (std::size_t i = 0; i < in.signals.size(); ++i) {
    for (const int lane : in.signals[i].lane_indices) add("signals[" + std::to_string(i) + "].lanes", lane);
  }
  return out;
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
  const auto snapshot = vil::planner_node::read_planner_snapshot(snapshot_path);
  if (!snapshot) {
    std::fprintf(stderr, "vil-plan: %s\n", snapshot.error().message.c_str());
    return 2;
  }
  config.core.strategy = snapshot.value().strategy;
  if (snapshot.value().road) config.core.road = *snapshot.value().road;
  const vp::PlannerInputs& inputs = snapshot.value().inputs;
  if (const auto lanes = lanes_beyond(inputs, config.core.road.lane_count); !lanes.empty()) {
    std::fprintf(stderr, "vil-plan: %s: %s beyond the road's %d lanes (%s)\n", snapshot_path.c_str(), lanes.c_str(),
                 config.core.road.lane_count, snapshot.value().road ? "its road" : "the planner configuration's road");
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
