#include "vil/twin/signal_programme.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vil::twin {

std::optional<SignalPhase> link_colour(char state) {
  switch (state) {
    case 'G':
    case 'g': return SignalPhase::kGreen;
    case 'y':
    case 'Y': return SignalPhase::kYellow;
    case 'r':
    case 'R':
    case 's':
    case 'u': return SignalPhase::kRed;
    default: return std::nullopt;
  }
}

namespace {

std::optional<SignalPhase> colour_at(const std::vector<ProgrammePhase>& phases, std::size_t phase, int link) {
  const std::string& state = phases[phase].state;
  return static_cast<std::size_t>(link) < state.size() ? link_colour(state[static_cast<std::size_t>(link)])
                                                       : std::nullopt;
}

}  // namespace

core::Result<SignalTiming> link_timing(const std::vector<ProgrammePhase>& phases, int link_index, int phase_index,
                                       double time_left_in_phase_s) {
  if (phases.empty() || phase_index < 0 || static_cast<std::size_t>(phase_index) >= phases.size()) {
    return core::make_error("signal programme: phase index " + std::to_string(phase_index) + " outside 0.." +
                            std::to_string(static_cast<int>(phases.size()) - 1));
  }
  const std::size_t n = phases.size();
  const auto current = colour_at(phases, static_cast<std::size_t>(phase_index), link_index);
  if (!current) {
    return core::make_error("signal programme: link " + std::to_string(link_index) + " has no colour in phase " +
                            std::to_string(phase_index));
  }
  SignalTiming timing;
  timing.phase = *current;
  timing.remaining_s = std::max(0.0, time_left_in_phase_s);
  // Walk one full cycle after the current phase, merging same-colour phases.
  std::size_t interval = 0;  // 0: still in the current colour, 1..2: timing.next
  for (std::size_t k = 1; k <= n && interval <= timing.next.size(); ++k) {
    const std::size_t p = (static_cast<std::size_t>(phase_index) + k) % n;
    const auto colour = colour_at(phases, p, link_index);
    if (!colour) {
      return core::make_error("signal programme: link " + std::to_string(link_index) + " has no colour in phase " +
                              std::to_string(p));
    }
    const SignalPhase previous = interval == 0 ? timing.phase : timing.next[interval - 1].phase;
    if (*colour != previous) {
      ++interval;
      if (interval > timing.next.size()) {
        break;
      }
      timing.next[interval - 1] = {*colour, 0.0};
    }
    if (interval == 0) {
      timing.remaining_s += phases[p].duration_s;
    } else {
      timing.next[interval - 1].duration_s += phases[p].duration_s;
    }
  }
  return timing;
}

std::vector<ThroughSignalGroup> group_through_links(const std::vector<ProgrammePhase>& phases,
                                                    const std::vector<LaneLink>& lane_links) {
  const auto same_sequence = [&phases](int a, int b) {
    for (std::size_t k = 0; k < phases.size(); ++k) {
      if (colour_at(phases, k, a) != colour_at(phases, k, b)) {
        return false;
      }
    }
    return true;
  };
  std::vector<ThroughSignalGroup> groups;
  for (const auto& ll : lane_links) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const ThroughSignalGroup& g) { return same_sequence(g.link_index, ll.link_index); });
    if (it == groups.end()) {
      groups.push_back({ll.link_index + 1, ll.link_index, {}});
      it = std::prev(groups.end());
    }
    if (std::find(it->lane_indices.begin(), it->lane_indices.end(), ll.lane_index) == it->lane_indices.end()) {
      it->lane_indices.push_back(ll.lane_index);
    }
  }
  for (auto& g : groups) {
    std::sort(g.lane_indices.begin(), g.lane_indices.end());
  }
  return groups;
}

ProgrammePosition position_at_cycle_time(const std::vector<ProgrammePhase>& phases, double cycle_time_s) {
  double cycle_s = 0.0;
  for (const auto& p : phases) {
    cycle_s += p.duration_s;
  }
  if (phases.empty() || cycle_s <= 0.0) {
    return {};
  }
  double t = std::fmod(cycle_time_s, cycle_s);
  if (t < 0.0) {
    t += cycle_s;
  }
  for (std::size_t k = 0; k < phases.size(); ++k) {
    if (t < phases[k].duration_s) {
      return {static_cast<int>(k), phases[k].duration_s - t};
    }
    t -= phases[k].duration_s;
  }
  return {static_cast<int>(phases.size()) - 1, 0.0};
}

namespace {

// The time left in `phase` that gives `link` its reported remaining time:
// remaining = time left + the following phases of the same colour.
std::optional<double> time_left_for(const std::vector<ProgrammePhase>& phases, int phase, const ReportedLink& link) {
  const double duration = phases[static_cast<std::size_t>(phase)].duration_s;
  auto full = link_timing(phases, link.link_index, phase, duration);
  if (!full || full.value().phase != link.phase) {
    return std::nullopt;
  }
  return link.remaining_s - (full.value().remaining_s - duration);
}

}  // namespace

std::optional<ProgrammePosition> programme_position(const std::vector<ProgrammePhase>& phases,
                                                    const std::vector<ReportedLink>& reported, double tolerance_s) {
  if (reported.empty()) {
    return std::nullopt;
  }
  std::optional<ProgrammePosition> best;
  double best_spread = std::numeric_limits<double>::infinity();
  for (int p = 0; p < static_cast<int>(phases.size()); ++p) {
    const double duration = phases[static_cast<std::size_t>(p)].duration_s;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    bool fits = true;
    for (const auto& link : reported) {
      const auto left = time_left_for(phases, p, link);
      if (!left || *left < -tolerance_s || *left > duration + tolerance_s) {
        fits = false;
        break;
      }
      lo = std::min(lo, *left);
      hi = std::max(hi, *left);
    }
    if (fits && hi - lo <= 2.0 * tolerance_s && hi - lo < best_spread) {
      best_spread = hi - lo;
      best = ProgrammePosition{p, std::clamp(0.5 * (lo + hi), 0.0, duration)};
    }
  }
  return best;
}

}  // namespace vil::twin
