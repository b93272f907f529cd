#include "vil/twin/signal_programme.hpp"

#include <algorithm>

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

}  // namespace vil::twin
