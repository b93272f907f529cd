#pragma once

#include <optional>
#include <string>

#include "vil/config/config_reader.hpp"
#include "vil/core/result.hpp"
#include "vil/planner/planner_core.hpp"

namespace vil::planner_node {

namespace vp = vil::planner;

// One instant of the planner's inputs with the road and strategy to plan it
// for: what `vil plan` plans, what `vil dump --snapshot-at` exports from a
// recording. Its file format is documented in deploy/scenarios/snapshot_example.yaml.
struct PlannerSnapshot {
  vp::Strategy strategy = vp::Strategy::kProposed;
  // nullopt: the planner configuration's road (a recording does not carry one).
  std::optional<vp::RoadGeometry> road;
  vp::PlannerInputs inputs;
};

// The `road` section, of a snapshot and of planner.yaml.
void read_road(config::ConfigReader r, vp::RoadGeometry& road);
// The most lanes a road section accepts.
constexpr int kMaxLaneCount = 6;

// The one reader. An error names the key and the value; unknown keys are errors.
core::Result<PlannerSnapshot> read_planner_snapshot(const std::string& path);
// The one writer: YAML that read_planner_snapshot reads back equal, each
// number exactly. `origin` (where the inputs came from) is its first comment.
std::string planner_snapshot_yaml(const PlannerSnapshot& snapshot, const std::string& origin);

}  // namespace vil::planner_node
