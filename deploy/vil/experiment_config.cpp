#include "experiment_config.hpp"

#include <algorithm>
#include <sstream>

#include "domain_pick.hpp"

namespace vil::front {

namespace {

constexpr int kMaxSeeds = 1000;
constexpr int kMaxJobs = 16;

}  // namespace

std::string demand_scale_text(double scale) {
  std::ostringstream o;
  o << scale;
  return o.str();
}

core::Status demand_scales_valid(const std::vector<double>& scales) {
  if (scales.empty())
    return core::make_error("the list is empty; name at least one scale (1 is the scenario's demand)");
  for (std::size_t i = 0; i < scales.size(); ++i) {
    if (std::find(scales.begin(), scales.begin() + static_cast<std::ptrdiff_t>(i), scales[i]) !=
        scales.begin() + static_cast<std::ptrdiff_t>(i)) {
      return core::make_error("scale " + demand_scale_text(scales[i]) + " is listed twice");
    }
  }
  return core::Ok{};
}

core::Status read_experiment_config(config::ConfigReader& file, ExperimentArgs& args) {
  auto e = file.section("experiment");
  args.runs = static_cast<int>(e.integer("runs", 1, kMaxSeeds));
  args.first_seed = static_cast<int>(e.integer("first_seed", 0, 1'000'000));
  args.jobs = static_cast<int>(e.integer("jobs", 1, kMaxJobs));
  args.cpu_per_run = e.flag("cpu_per_run");
  args.duration_s = e.number("duration_s", 1.0, 86'400.0);
  args.first_domain = static_cast<int>(e.integer("first_domain", 0, kLastDdsDomain));
  args.scenario = e.text("scenario");
  args.planner_config = e.text("planner_config");
  args.demand_scales = e.number_list("demand_scale", twin::kMinDemandScale, twin::kMaxDemandScale);
  args.executor = e.choice("executor", {"local", "slurm"});
  auto slurm = e.section("slurm");
  args.slurm.partition = slurm.text("partition");
  args.slurm.time_limit = slurm.text("time_limit");
  args.slurm.cpus_per_task = static_cast<int>(slurm.integer("cpus_per_task", 1, 256));
  args.slurm.sbatch_options = slurm.text_list("sbatch_options");
  const bool listed = e.has("strategies");
  const auto strategies = e.choice_list("strategies", kExperimentStrategies);
  auto status = file.finish();
  if (!status) return status;
  if (listed && strategies.empty()) {
    return core::make_error(
        file.origin() +
        ": invalid configuration:\n  - key 'experiment.strategies': the list is empty; name at least one");
  }
  args.strategies = strategies;
  if (auto ok = demand_scales_valid(args.demand_scales); !ok) {
    return core::make_error(file.origin() +
                            ": invalid configuration:\n  - key 'experiment.demand_scale': " + ok.error().message);
  }
  return status;
}

}  // namespace vil::front
