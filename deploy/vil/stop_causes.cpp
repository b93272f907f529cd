#include "stop_causes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <utility>

namespace vil::front {

namespace {

constexpr double kLineBehindM = 5.0;  // a stop this far past a line (the reference point beyond it) is still at it
constexpr double kPassedBeyondLineM = 5.0;
constexpr double kCrossedBeforeS =
    2.0;  // other-lane traffic that reached the ego's place just before it stopped counts
constexpr double kNotAtALightM = 200.0;  // a queue's tail this far back is still at its light; bus stops are farther
constexpr double kPastAMidblockStopM = 30.0;  // away from a light, "passed" once this far beyond the ego's place

using Track = std::vector<const NeighbourSample*>;  // one vehicle, in time order

struct Light {
  std::string signal;
  double stop_line_s_m = 0.0;
};

std::optional<Light> next_light(const std::vector<SignalInterval>& signals, double s_m) {
  std::set<std::pair<double, std::string>> lines;
  for (const auto& i : signals) lines.emplace(i.stop_line_s_m, i.signal);
  for (const auto& [line_s, name] : lines) {
    if (line_s >= s_m - kLineBehindM) return Light{name, line_s};
  }
  return std::nullopt;
}

std::string phase_at(const std::vector<SignalInterval>& signals, const std::string& name, double t) {
  for (const auto& i : signals) {
    if (i.signal == name && i.start_s <= t && t < i.end_s) return i.phase;
  }
  return "unknown";
}

double green_in_s(const std::vector<SignalInterval>& signals, const std::string& name, double t) {
  if (phase_at(signals, name, t) == "green") return 0.0;
  double onset = -1.0;
  for (const auto& i : signals) {
    if (i.signal == name && i.phase == "green" && i.start_s > t && (onset < 0.0 || i.start_s < onset)) {
      onset = i.start_s;
    }
  }
  return onset < 0.0 ? -1.0 : std::round((onset - t) * 10.0) / 10.0;
}

// Whether a track, from `from` on and while it stays in its lane, goes from
// s_from past s_to without a full stop.
bool passed_without_stopping(const Track& track, std::size_t from, double s_from, double s_to) {
  const int lane = track[from]->lane_index;
  std::optional<double> slow_since;
  for (std::size_t k = from; k < track.size() && track[k]->lane_index == lane; ++k) {
    const auto& p = *track[k];
    if (p.s_m < s_from) continue;
    if (p.s_m > s_to) return true;
    if (p.speed_mps < kStopSpeedMps) {
      if (!slow_since) slow_since = p.t_s;
      if (p.t_s - *slow_since >= kStopMinS) return false;
    } else {
      slow_since.reset();
    }
  }
  return false;  // out of view, or the run ended before it got there
}

// Vehicles outside `lane` that reached s0 within [t0 - kCrossedBeforeS, t1]
// and went on past the light in the lane they reached it in, without a full stop.
int other_lane_passed(const std::map<int, Track>& tracks, const FullStop& stop, double line_s) {
  int passed = 0;
  for (const auto& [id, track] : tracks) {
    for (std::size_t i = 1; i < track.size(); ++i) {
      const auto &a = *track[i - 1], &b = *track[i];
      if (a.lane_index != b.lane_index || b.lane_index == stop.lane_index || !(a.s_m < stop.s_m && stop.s_m <= b.s_m) ||
          !(stop.t_s - kCrossedBeforeS <= b.t_s && b.t_s <= stop.end_s)) {
        continue;
      }
      passed += passed_without_stopping(track, i - 1, stop.s_m, line_s + kPassedBeyondLineM) ? 1 : 0;
      break;
    }
  }
  return passed;
}

// The vehicles of the world sample nearest to t.
std::vector<const NeighbourSample*> snapshot_at(const std::map<double, std::vector<const NeighbourSample*>>& by_time,
                                                double t) {
  if (by_time.empty()) return {};
  auto after = by_time.lower_bound(t);
  if (after == by_time.end()) return std::prev(after)->second;
  if (after == by_time.begin()) return after->second;
  const auto before = std::prev(after);
  return t - before->first <= after->first - t ? before->second : after->second;
}

StopFinding classify(const FullStop& stop, const StopWorld& world, const std::map<int, Track>& tracks,
                     const std::vector<const NeighbourSample*>& snapshot) {
  const auto light = next_light(world.signals, stop.s_m);
  const bool at_light = light && light->stop_line_s_m - stop.s_m <= kNotAtALightM;
  StopFinding f;
  const double line_s = at_light ? light->stop_line_s_m : stop.s_m + kPastAMidblockStopM;
  f.to_line_m = line_s - stop.s_m;
  if (at_light) {
    f.signal = light->signal;
    f.phase = phase_at(world.signals, f.signal, stop.t_s);
    f.green_in_s = green_in_s(world.signals, f.signal, stop.t_s);
  }
  f.own_lane_ahead = static_cast<int>(std::count_if(snapshot.begin(), snapshot.end(), [&](const NeighbourSample* n) {
    return n->lane_index == stop.lane_index && stop.s_m < n->s_m && n->s_m <= line_s + kLineBehindM;
  }));
  f.other_lane_passed = other_lane_passed(tracks, stop, line_s);
  if (f.other_lane_passed > 0) {
    f.cause = StopCause::kOtherLanePassed;
  } else if (!at_light) {
    f.cause = StopCause::kNotAtLight;
  } else if (f.phase == "red" || f.phase == "yellow") {
    f.cause = f.own_lane_ahead == 0 ? StopCause::kRedFirstAtLine : StopCause::kRedInQueue;
  } else {
    f.cause = StopCause::kGreenInQueue;
  }
  return f;
}

}  // namespace

const char* stop_cause_name(StopCause c) {
  switch (c) {
    case StopCause::kOtherLanePassed: return "other lane passed";
    case StopCause::kRedFirstAtLine: return "red, first at the line";
    case StopCause::kRedInQueue: return "red, in a queue";
    case StopCause::kGreenInQueue: return "green, in a queue";
    case StopCause::kNotAtLight: break;
  }
  return "not at a light";
}

const char* stop_cause_key(StopCause c) {
  switch (c) {
    case StopCause::kOtherLanePassed: return "other_lane_passed";
    case StopCause::kRedFirstAtLine: return "red_first_at_line";
    case StopCause::kRedInQueue: return "red_in_queue";
    case StopCause::kGreenInQueue: return "green_in_queue";
    case StopCause::kNotAtLight: break;
  }
  return "not_at_a_light";
}

std::vector<StopFinding> classify_stops(const std::vector<FullStop>& stops, const StopWorld& world) {
  if (stops.empty()) return {};
  std::map<int, Track> tracks;
  std::map<double, std::vector<const NeighbourSample*>> by_time;
  for (const auto& n : world.neighbours) {
    tracks[n.id].push_back(&n);
    by_time[n.t_s].push_back(&n);
  }
  for (auto& [id, track] : tracks) {
    std::stable_sort(track.begin(), track.end(),
                     [](const NeighbourSample* a, const NeighbourSample* b) { return a->t_s < b->t_s; });
  }
  std::vector<StopFinding> out;
  for (const auto& stop : stops) out.push_back(classify(stop, world, tracks, snapshot_at(by_time, stop.t_s)));
  return out;
}

std::array<int, kStopCauseCount> count_by_cause(const std::vector<StopFinding>& findings) {
  std::array<int, kStopCauseCount> n{};
  for (const auto& f : findings) ++n[static_cast<std::size_t>(f.cause)];
  return n;
}

}  // namespace vil::front
