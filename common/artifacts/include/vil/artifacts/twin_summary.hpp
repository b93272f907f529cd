#pragma once

// The twin's summary of one run (`vil-twin --summary FILE`): what the run
// did in SUMO. Written by the twin at exit, read by `vil experiment` and
// `vil drill`.

#include <cstdint>
#include <string>

#include "vil/core/result.hpp"

namespace vil::artifacts {

struct TwinSummary {
  std::string scenario;
  std::uint64_t seed = 0;
  double demand_scale = 1.0;  // SUMO's --scale of the scenario's demand
  std::uint64_t steps = 0;
  std::uint64_t collisions = 0;
  std::uint64_t ego_collisions = 0;
  std::uint64_t emergency_braking = 0;  // vehicle-steps
  double ego_s_m = 0.0;
  bool route_complete = false;
};

core::Status write_twin_summary(const std::string& path, const TwinSummary& summary);
core::Result<TwinSummary> read_twin_summary(const std::string& path);

}  // namespace vil::artifacts
