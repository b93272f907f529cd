#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vil/core/result.hpp"
#include "vil/twin/signal_plan.hpp"

namespace vil::twin {

// One phase of a SUMO traffic-light programme: its duration and one state
// character per controlled link (SUMO's link index).
struct ProgrammePhase {
  double duration_s = 0.0;
  std::string state;
};

// The colour a SUMO link-state character shows a driver: G/g green, y/Y
// yellow, r/R/s/u red (u is red-yellow, still a stop); o/O (off) and
// anything else have no phase.
std::optional<SignalPhase> link_colour(char state);

// Phase, remaining time and the next two colour intervals of one link, from
// the programme, the current phase index and the time left in it. Consecutive
// programme phases of the same colour for the link merge into one interval.
core::Result<SignalTiming> link_timing(const std::vector<ProgrammePhase>& phases, int link_index, int phase_index,
                                       double time_left_in_phase_s);

// The route lanes an intersection's through links serve, grouped so that
// lanes whose link shows the same colour in every phase share one signal
// group (numbered link index + 1, as J2735 signal groups are 1..255).
struct LaneLink {
  int lane_index = 0;
  int link_index = 0;
};
struct ThroughSignalGroup {
  int signal_group = 0;
  int link_index = 0;
  std::vector<int> lane_indices;
};
std::vector<ThroughSignalGroup> group_through_links(const std::vector<ProgrammePhase>& phases,
                                                    const std::vector<LaneLink>& lane_links);

// Where a programme stands: the phase index and the time left in it.
struct ProgrammePosition {
  int phase_index = 0;
  double time_left_s = 0.0;
};

// The position `cycle_time_s` seconds into the cycle (wrapped into it),
// the first phase starting at 0.
ProgrammePosition position_at_cycle_time(const std::vector<ProgrammePhase>& phases, double cycle_time_s);

// The position at which every reported link shows its reported colour with
// its reported time remaining (within `tolerance_s`): how a simulated light
// is set to follow an actual one. nullopt when no position of the programme
// explains the report (the actual light runs another plan).
struct ReportedLink {
  int link_index = 0;
  SignalPhase phase = SignalPhase::kRed;
  double remaining_s = 0.0;
};
std::optional<ProgrammePosition> programme_position(const std::vector<ProgrammePhase>& phases,
                                                    const std::vector<ReportedLink>& reported,
                                                    double tolerance_s = 0.15);

}  // namespace vil::twin
