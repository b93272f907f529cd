#pragma once

// The fixed-time signal plan of the actual lights: what the roadside unit
// broadcasts, and the same programme as the twin's SUMO lights (both are
// written by deploy/scenarios/make_corridor.py from one table).

#include <cstdint>
#include <string>
#include <vector>

#include "vil/config/config_reader.hpp"
#include "vil/twin/signal_programme.hpp"

namespace vil::spat {

struct PlannedIntersection {
  std::string tls_id;              // the SUMO traffic light of the same programme
  std::uint16_t j2735_id = 0;      // IntersectionID on the air
  double offset_s = 0.0;           // the cycle starts offset_s after every multiple of the cycle (UTC)
  std::vector<int> through_links;  // per route lane, the link index of its through movement
  std::vector<twin::ProgrammePhase> phases;
  int link_count() const { return phases.empty() ? 0 : static_cast<int>(phases.front().state.size()); }
};

struct SignalPlan {
  std::vector<PlannedIntersection> intersections;
  const PlannedIntersection* find(const std::string& tls_id) const;
};

// Reads the `intersections` list; the reader records every problem (finish() reports them).
SignalPlan read_signal_plan(config::ConfigReader& reader);
// What YAML types cannot say: every phase has a state for every link, and
// every through link exists. The error names the light and the field.
core::Status check_signal_plan(const SignalPlan& plan);

}  // namespace vil::spat
