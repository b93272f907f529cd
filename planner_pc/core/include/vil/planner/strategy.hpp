#pragma once

#include <array>
#include <optional>
#include <set>
#include <string>

namespace vil::planner {

// What the experiment compares: the paper's strategies, its two halves (for
// the ablation), and the lane planner's (issue 37) with its two halves.
enum class Strategy {
  kProposed,          // lane selector + energy-aware lane keeping + lane changes
  kBaseline,          // lane keeping without the energy term, no lane selector
  kSelectorOnly,      // lane selector + baseline speed planner
  kEnergyOnly,        // energy-aware lane keeping, no lane changes
  kEnergyOnlyTimed,   // ... with the timed approach
  kLanePlanner,       // the lane planner's lanes and arrivals + energy-aware lane keeping + lane changes
  kLanePlannerLanes,  // its lane choice with the baseline speed planner
  kLanePlannerSpeed,  // its arrivals in the ego's own lane, energy-aware, no lane changes
};

// The names, in the order of the enum: configuration files and flags use them.
inline constexpr std::array<const char*, 8> kStrategyNames = {
    "proposed",          "baseline",     "selector_only",      "energy_only",
    "energy_only_timed", "lane_planner", "lane_planner_lanes", "lane_planner_speed"};

inline const char* to_string(Strategy s) {
  return kStrategyNames[static_cast<std::size_t>(s)];
}

inline std::set<std::string> strategy_name_set() {
  return {kStrategyNames.begin(), kStrategyNames.end()};
}

inline std::optional<Strategy> parse_strategy(const std::string& text) {
  for (std::size_t i = 0; i < kStrategyNames.size(); ++i) {
    if (text == kStrategyNames[i]) return static_cast<Strategy>(i);
  }
  return std::nullopt;
}

}  // namespace vil::planner
