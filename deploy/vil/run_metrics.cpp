#include "run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>
#include <utility>

namespace vil::front {

namespace {

constexpr double kJoulesPerKwh = 3.6e6;
constexpr double kLaneHoldS = 1.0;
constexpr std::uint64_t kBootstrapSeed =
    20'130'601;  // a lane counts as changed once the ego has been in the new one this long

std::vector<FullStop> full_stops(const std::vector<EgoSample>& ego) {
  std::vector<FullStop> stops;
  const EgoSample* slow_since = nullptr;
  bool counted = false;
  for (const auto& e : ego) {
    if (e.speed_mps < kStopSpeedMps) {
      slow_since = slow_since == nullptr ? &e : slow_since;
      if (!counted && e.t_s - slow_since->t_s >= kStopMinS) {
        stops.push_back({slow_since->t_s, ego.back().t_s, e.s_m, e.lane_index});
        counted = true;
      }
    } else {
      if (counted) stops.back().end_s = e.t_s;
      slow_since = nullptr;
      counted = false;
    }
  }
  return stops;
}

std::vector<RouteEvent> lane_changes(const std::vector<EgoSample>& ego) {
  std::vector<RouteEvent> changes;
  if (ego.empty()) {
    return changes;
  }
  int lane = ego.front().lane_index, candidate = lane;
  const EgoSample* candidate_since = &ego.front();
  for (const auto& e : ego) {
    if (e.lane_index == lane) {
      candidate = lane;
    } else if (e.lane_index != candidate) {
      candidate = e.lane_index;
      candidate_since = &e;
    } else if (e.t_s - candidate_since->t_s >= kLaneHoldS) {
      lane = candidate;
      changes.push_back({candidate_since->t_s, candidate_since->s_m, lane});
    }
  }
  return changes;
}

double measured_energy_j(const std::vector<EnergySample>& energy) {
  double j = 0.0;
  for (std::size_t i = 1; i < energy.size(); ++i) {
    const double dt = energy[i].t_s - energy[i - 1].t_s;
    j += dt * (energy[i].fuel_power_w + energy[i].battery_power_w);
  }
  return j;
}

double lateral_error_p99_m(const std::vector<EgoSample>& ego) {
  std::vector<double> e;
  for (const auto& x : ego) {
    if (x.keeping_lane) e.push_back(std::fabs(x.e_y_m));
  }
  if (e.empty()) return -1.0;
  const auto at = e.begin() + static_cast<std::ptrdiff_t>(std::floor(0.99 * static_cast<double>(e.size() - 1)));
  std::nth_element(e.begin(), at, e.end());
  return *at;
}

int engine_starts(const std::vector<EnergySample>& energy) {
  int starts = 0;
  for (std::size_t i = 0; i < energy.size(); ++i) {
    starts += energy[i].fuel_power_w > 0.0 && (i == 0 || energy[i - 1].fuel_power_w <= 0.0) ? 1 : 0;
  }
  return starts;
}

// The ego's sample at (or just before) time t, by binary search.
const EgoSample* ego_at(const std::vector<EgoSample>& ego, double t) {
  auto it = std::upper_bound(ego.begin(), ego.end(), t, [](double v, const EgoSample& e) { return v < e.t_s; });
  return it == ego.begin() ? nullptr : &*std::prev(it);
}

// Bumper-to-bumper gaps in the ego's lane: to anyone, and to vehicles ahead.
std::pair<double, double> min_gaps_m(const MetricsInputs& in) {
  double any = -1.0, ahead = -1.0;
  const auto keep_min = [](double& m, double g) { m = m < 0.0 ? g : std::min(m, g); };
  for (const auto& n : in.neighbours) {
    const auto* e = ego_at(in.ego, n.t_s);
    if (e == nullptr || e->lane_index != n.lane_index) {
      continue;
    }
    const double g = std::fabs(n.s_m - e->s_m) - 0.5 * (n.length_m + in.ego_length_m);
    keep_min(any, g);
    if (n.s_m > e->s_m) {
      keep_min(ahead, g);
    }
  }
  return {any, ahead};
}

}  // namespace

double model_energy_j(const std::vector<TorqueSample>& torque, double c1, double c2) {
  double j = 0.0;
  for (std::size_t i = 1; i < torque.size(); ++i) {
    const auto& s = torque[i];
    j += (s.t_s - torque[i - 1].t_s) * std::max(c1 * s.wheel_torque_nm * s.speed_mps + c2 * s.speed_mps, 0.0);
  }
  return j;
}

RunMetrics compute_run_metrics(const MetricsInputs& in) {
  RunMetrics m;
  if (!in.ego.empty()) {
    m.distance_m = in.ego.back().s_m - in.ego.front().s_m;
    m.travel_time_s = in.ego.back().t_s - in.ego.front().t_s;
  }
  const auto stops = full_stops(in.ego);
  for (const auto& f : stops) m.stops.push_back({f.t_s, f.s_m, f.lane_index});
  m.stop_findings = classify_stops(stops, {in.signals, in.neighbours});
  m.stops_by_cause = count_by_cause(m.stop_findings);
  m.lane_change_points = lane_changes(in.ego);
  m.full_stops = static_cast<int>(m.stops.size());
  m.lane_changes = static_cast<int>(m.lane_change_points.size());
  m.energy_kwh = measured_energy_j(in.energy) / kJoulesPerKwh;
  m.engine_starts = engine_starts(in.energy);
  m.lateral_error_p99_m = lateral_error_p99_m(in.ego);
  m.model_energy_kwh = model_energy_j(in.torque, in.c1, in.c2) / kJoulesPerKwh;
  m.mpge = m.energy_kwh > 0.0 ? (m.distance_m / kMetersPerMile) / (m.energy_kwh / kGallonEquivalentKwh) : 0.0;
  std::tie(m.min_gap_m, m.min_gap_ahead_m) = min_gaps_m(in);
  for (std::size_t i = 0; i < in.failsafe.size(); ++i) {
    m.failsafe_activations += in.failsafe[i] && (i == 0 || !in.failsafe[i - 1]) ? 1 : 0;
  }
  for (const auto& e : in.lane_change_ends) {
    if (e.outcome >= kLaneChangeOutcomeCount) continue;
    ++m.lane_change_outcomes[e.outcome];
    ++m.lane_change_requests;
    if (!e.committed) continue;
    ++m.committed_outcomes[e.outcome];
    ++m.lane_changes_committed;
  }
  for (const auto& p : in.plans) {
    m.lane_change_failures += p.lane_change_backup ? 1 : 0;
    m.emergency_stop_plans += p.emergency_stop ? 1 : 0;
  }
  return m;
}

std::vector<TracePoint> run_trace(const MetricsInputs& in, double period_s) {
  std::vector<TracePoint> trace;
  double energy_j = 0.0;
  std::size_t k = 1;
  for (const auto& e : in.ego) {
    if (!trace.empty() && e.t_s < trace.back().t_s + period_s) continue;
    for (; k < in.energy.size() && in.energy[k].t_s <= e.t_s; ++k) {
      energy_j +=
          (in.energy[k].t_s - in.energy[k - 1].t_s) * (in.energy[k].fuel_power_w + in.energy[k].battery_power_w);
    }
    trace.push_back({e.t_s, e.s_m, e.speed_mps, energy_j / kJoulesPerKwh, e.lane_index});
  }
  return trace;
}

std::vector<SignalInterval> signal_intervals(const std::vector<SignalSample>& samples) {
  std::vector<SignalInterval> done;
  std::map<std::string, SignalInterval> open;  // per signal, the interval its last sample belongs to
  for (const auto& x : samples) {
    auto it = open.find(x.signal);
    if (it != open.end()) {
      it->second.end_s = x.t_s;
      if (it->second.phase == x.phase) continue;
      done.push_back(it->second);
      open.erase(it);
    }
    open.emplace(x.signal, SignalInterval{x.signal, x.stop_line_s_m, x.phase, x.t_s, x.t_s});
  }
  for (auto& [signal, interval] : open) done.push_back(interval);
  std::stable_sort(done.begin(), done.end(), [](const SignalInterval& a, const SignalInterval& b) {
    return a.signal != b.signal ? a.signal < b.signal : a.start_s < b.start_s;
  });
  return done;
}

PairedChange paired_change(const std::vector<SeedFigure>& reference, const std::vector<SeedFigure>& strategy,
                           bool higher_is_better, double same_within) {
  std::vector<double> differences;
  for (const auto& x : strategy) {
    const auto ref =
        std::find_if(reference.begin(), reference.end(), [&](const SeedFigure& r) { return r.seed == x.seed; });
    if (ref != reference.end()) differences.push_back(x.value - ref->value);
  }
  PairedChange c;
  c.seeds = differences.size();
  if (differences.empty()) return c;
  for (double d : differences) {
    c.mean += d / static_cast<double>(c.seeds);
    if (std::abs(d) > same_within) ++((d > 0.0) == higher_is_better ? c.better : c.worse);
  }
  if (c.seeds > 1) {
    for (double d : differences) c.sd += (d - c.mean) * (d - c.mean) / static_cast<double>(c.seeds - 1);
    c.sd = std::sqrt(c.sd);
  }
  std::tie(c.interval_95_low, c.interval_95_high) = bootstrap_interval_95(differences);
  return c;
}

std::pair<double, double> bootstrap_interval_95(const std::vector<double>& values, int resamples) {
  if (values.empty() || resamples < 1) return {0.0, 0.0};
  std::mt19937_64 draw(kBootstrapSeed);
  std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (auto& mean : means) {
    double sum = 0.0;
    for (std::size_t k = 0; k < values.size(); ++k) sum += values[pick(draw)];
    mean = sum / static_cast<double>(values.size());
  }
  std::sort(means.begin(), means.end());
  const auto at = [&](double q) {
    return means[static_cast<std::size_t>(std::lround(q * static_cast<double>(means.size() - 1)))];
  };
  return {at(0.025), at(0.975)};
}

}  // namespace vil::front
