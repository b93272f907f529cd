#include "vil/artifacts/twin_summary.hpp"

#include <nlohmann/json.hpp>

#include "vil/artifacts/json_file.hpp"

namespace vil::artifacts {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TwinSummary, scenario, seed, demand_scale, steps, collisions, ego_collisions,
                                   emergency_braking, ego_s_m, route_complete)

core::Status write_twin_summary(const std::string& path, const TwinSummary& summary) {
  return write_json_file(path, nlohmann::json(summary));
}

core::Result<TwinSummary> read_twin_summary(const std::string& path) {
  return read_json_file<TwinSummary>(path, "twin summary");
}

}  // namespace vil::artifacts
