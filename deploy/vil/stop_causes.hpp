#pragma once

// What stopped the ego, stop by stop: for each full stop, the next stop
// line, the signal's phase when the stop began, the vehicles standing
// between the ego and the line in its own lane, and whether a vehicle in
// another lane went past the ego's place, and on through that light,
// without a full stop of its own. That last is the stop a lane choice could
// at best have avoided: an upper bound, since the ego would still have had
// to reach that lane in time, and its arrival there would have changed the
// traffic. A pure core over the run's samples.

#include <array>
#include <string>
#include <vector>

#include "run_samples.hpp"

namespace vil::front {

enum class StopCause { kOtherLanePassed, kRedFirstAtLine, kRedInQueue, kGreenInQueue, kNotAtLight };
constexpr std::size_t kStopCauseCount = 5;
// "other lane passed", ...: the names the table, the JSON and the report use.
const char* stop_cause_name(StopCause c);
// other_lane_passed, ...: the same as keys.
const char* stop_cause_key(StopCause c);

struct StopFinding {
  StopCause cause = StopCause::kNotAtLight;
  std::string signal;          // "intersection/group" of the next stop line; empty away from a light
  std::string phase = "none";  // its phase when the stop began: red, yellow, green, unknown; none away from a light
  double to_line_m = 0.0;      // from the ego's place to that line
  int own_lane_ahead = 0;      // vehicles between the ego and the line in its lane
  int other_lane_passed = 0;   // vehicles in another lane that passed the ego's place and the light
  double green_in_s = -1.0;    // to the light's next green onset (0 in green); -1: not in the run, or no light
};

// The world of one run as the classification reads it: every signal's
// phase intervals, and every surrounding vehicle's samples (any order).
struct StopWorld {
  std::vector<SignalInterval> signals;
  std::vector<NeighbourSample> neighbours;
};

std::vector<StopFinding> classify_stops(const std::vector<FullStop>& stops, const StopWorld& world);

// How many stops had each cause, indexed by StopCause.
std::array<int, kStopCauseCount> count_by_cause(const std::vector<StopFinding>& findings);

}  // namespace vil::front
