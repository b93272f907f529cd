#include "vil/planner/lane_keeping.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vil::planner {

namespace {

constexpr int N = kHorizonSteps;
constexpr double kDt = kHorizonDt_s;
constexpr double kInf = 1e20;          // Ipopt reads >= 1e19 as no bound
constexpr double kTorqueScale = 1e-3;  // Nm -> kNm
constexpr double kPowerScale = 1e-4;   // W -> 10 kW

// Variable layout: s_0..s_N, v_0..v_N, T_0..T_{N-1}, then e_0..e_{N-1} when the energy term is on.
int iS(int i) {
  return i;
}
int iV(int i) {
  return N + 1 + i;
}
int iT(int i) {
  return 2 * (N + 1) + i;
}
int iE(int i) {
  return 2 * (N + 1) + N + i;
}

}  // namespace

double gap_bound(const LaneKeepingProblem& p, int i) {
  // (s_front - s) >= d_safe + (v - v_front) t_gap   <=>   s + t_gap v <= s_front - d_safe + v_front t_gap
  const double s_front = p.front->s_m + p.front->speed_mps * kDt * i;
  const double bound = s_front - p.d_safe_m + p.front->speed_mps * p.t_gap_s;
  // Full braking from the initial state (after the fixed first input).
  const double k = p.vehicle.speed_gain_mps_per_nm(kDt);
  double s = p.s0_m, v = p.v0_mps;
  for (int j = 0; j < i; ++j) {
    const double t = (j == 0 && p.fix_first_input) ? first_torque(p) : p.vehicle.torque_brake_min_nm;
    s += kDt * v;
    v = std::max(0.0, v + k * t);
  }
  return std::max(bound, s + p.t_gap_s * v + 1e-6);
}

// u_{0|k} = u_k, except that a brake torque held at standstill does not move
// the car backwards: the point-mass model would, so it is limited to v_1 >= 0.
double first_torque(const LaneKeepingProblem& p) {
  const double k = p.vehicle.speed_gain_mps_per_nm(kDt);
  const double t = std::clamp(p.torque0_nm, p.vehicle.torque_brake_min_nm, p.vehicle.torque_motor_max_nm);
  return std::max(t, -p.v0_mps / k);
}

double speed_upper_bound(const LaneKeepingProblem& p, int i) {
  if (i == 0) {
    return p.v0_mps;
  }
  const double k = p.vehicle.speed_gain_mps_per_nm(kDt);
  const double t0 = p.fix_first_input ? first_torque(p) : p.vehicle.torque_brake_min_nm;
  const double reachable = p.v0_mps + k * (t0 + p.vehicle.torque_brake_min_nm * (i - 1));
  return std::max(p.v_max_mps, reachable);
}

namespace {

class LaneKeepingNlp final : public NlpProblem {
 public:
  LaneKeepingNlp(const LaneKeepingProblem& p, const std::vector<double>& start, const NlpResult* warm = nullptr,
                 int shift = 0)
      : p_(p), start_(start), warm_(warm), shift_(shift) {
    k_torque_ = p.vehicle.speed_gain_mps_per_nm(kDt);
    n_gap_ = p.front ? N : 0;
    n_epi_ = p.energy_term ? N : 0;
    band0_.assign(N + 1, 0.0);
    band1_.assign(N + 1, 0.0);
    band2_.assign(N + 1, 0.0);
    const double ws = 2.0 * p.weights.smooth;
    for (int i = 0; i + 2 <= N; ++i) {  // (v_i - 2 v_{i+1} + v_{i+2})^2
      const double a[3] = {1.0, -2.0, 1.0};
      for (int r = 0; r < 3; ++r) {
        band0_[i + r] += ws * a[r] * a[r];
      }
      band1_[i] += ws * a[1] * a[0];
      band1_[i + 1] += ws * a[2] * a[1];
      band2_[i] += ws * a[2] * a[0];
    }
    for (int i = 0; i < N; ++i) {  // (v_i - v_{i+1})^2
      band0_[i] += ws;
      band0_[i + 1] += ws;
      band1_[i] -= ws;
    }
    for (int i = 0; i < N; ++i) {  // tracking
      band0_[i] += 2.0 * p.weights.track;
    }
  }

  int num_variables() const override { return 2 * (N + 1) + N + n_epi_; }
  int num_constraints() const override { return 2 * N + n_gap_ + n_epi_; }

  void bounds(double* xl, double* xu, double* gl, double* gu) const override {
    for (int i = 0; i <= N; ++i) {
      xl[iS(i)] = -kInf;
      xu[iS(i)] = kInf;
      xl[iV(i)] = 0.0;
      xu[iV(i)] = speed_upper_bound(p_, i);
    }
    xl[iS(0)] = xu[iS(0)] = p_.s0_m;
    xl[iV(0)] = xu[iV(0)] = p_.v0_mps;
    for (int i = 0; i < N; ++i) {
      xl[iT(i)] = p_.vehicle.torque_brake_min_nm;
      xu[iT(i)] = p_.vehicle.torque_motor_max_nm;
    }
    if (p_.fix_first_input) {
      xl[iT(0)] = xu[iT(0)] = first_torque(p_);
    }
    for (int i = 0; i < n_epi_; ++i) {
      xl[iE(i)] = 0.0;
      xu[iE(i)] = kInf;
    }
    for (int r = 0; r < 2 * N; ++r) {
      gl[r] = gu[r] = 0.0;
    }
    for (int i = 1; i <= n_gap_; ++i) {
      gl[2 * N + i - 1] = -kInf;
      gu[2 * N + i - 1] = gap_bound(p_, i);
    }
    for (int i = 0; i < n_epi_; ++i) {
      gl[2 * N + n_gap_ + i] = 0.0;
      gu[2 * N + n_gap_ + i] = kInf;
    }
  }

  void starting_point(double* x) const override { std::copy(start_.begin(), start_.end(), x); }

  // Torques are thousands of Nm and the epigraph's powers tens of kW against
  // metres and m/s: solved in kNm and 10 kW, Ipopt's steps stay balanced.
  bool scaling(double* xs, double* gs) const override {
    std::fill(xs, xs + num_variables(), 1.0);
    std::fill(gs, gs + num_constraints(), 1.0);
    for (int i = 0; i < N; ++i) {
      xs[iT(i)] = kTorqueScale;
    }
    for (int i = 0; i < n_epi_; ++i) {
      xs[iE(i)] = kPowerScale;
      gs[2 * N + n_gap_ + i] = kPowerScale;
    }
    return true;
  }

  // The previous solution's multipliers, shifted in time like the primal start.
  bool starting_multipliers(double* zl, double* zu, double* lambda) const override {
    if (warm_ == nullptr || static_cast<int>(warm_->z_lower.size()) != num_variables() ||
        static_cast<int>(warm_->lambda.size()) != num_constraints()) {
      return false;
    }
    const auto shift_block = [this](const std::vector<double>& from, double* to, int offset, int length) {
      for (int i = 0; i < length; ++i) {
        to[offset + i] = from[static_cast<std::size_t>(offset + std::min(i + shift_, length - 1))];
      }
    };
    const int blocks[][2] = {{iS(0), N + 1}, {iV(0), N + 1}, {iT(0), N}, {iE(0), n_epi_}};
    for (const auto& b : blocks) {
      shift_block(warm_->z_lower, zl, b[0], b[1]);
      shift_block(warm_->z_upper, zu, b[0], b[1]);
    }
    const int rows[][2] = {{0, N}, {N, N}, {2 * N, n_gap_}, {2 * N + n_gap_, n_epi_}};
    for (const auto& r : rows) {
      shift_block(warm_->lambda, lambda, r[0], r[1]);
    }
    return true;
  }

  double objective(const double* x) const override {
    const double* v = x + iV(0);
    double j = 0.0;
    for (int i = 0; i < N; ++i) {
      const double d1 = v[i] - v[i + 1];
      const double dt = v[i] - v_ref(i);
      j += p_.weights.smooth * d1 * d1 + p_.weights.track * dt * dt;
    }
    for (int i = 0; i + 2 <= N; ++i) {
      const double d2 = v[i] - 2.0 * v[i + 1] + v[i + 2];
      j += p_.weights.smooth * d2 * d2;
    }
    for (int i = 0; i < n_epi_; ++i) {
      j += energy_weight() * x[iE(i)];
    }
    return j;
  }

  void objective_gradient(const double* x, double* g) const override {
    std::fill(g, g + num_variables(), 0.0);
    const double* v = x + iV(0);
    // Quadratic part: H v + linear term of the tracking cost.
    for (int i = 0; i <= N; ++i) {
      double hv = band0_[i] * v[i];
      if (i >= 1) hv += band1_[i - 1] * v[i - 1];
      if (i + 1 <= N) hv += band1_[i] * v[i + 1];
      if (i >= 2) hv += band2_[i - 2] * v[i - 2];
      if (i + 2 <= N) hv += band2_[i] * v[i + 2];
      g[iV(i)] = hv - (i < N ? 2.0 * p_.weights.track * v_ref(i) : 0.0);
    }
    for (int i = 0; i < n_epi_; ++i) {
      g[iE(i)] = energy_weight();
    }
  }

  void constraints(const double* x, double* g) const override {
    for (int i = 0; i < N; ++i) {
      g[i] = x[iS(i + 1)] - x[iS(i)] - kDt * x[iV(i)];
      g[N + i] = x[iV(i + 1)] - x[iV(i)] - k_torque_ * x[iT(i)];
    }
    for (int i = 1; i <= n_gap_; ++i) {
      g[2 * N + i - 1] = x[iS(i)] + p_.t_gap_s * x[iV(i)];
    }
    for (int i = 0; i < n_epi_; ++i) {
      g[2 * N + n_gap_ + i] = x[iE(i)] - p_.energy.stage_power_w(x[iT(i)], x[iV(i)]);
    }
  }

  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const override {
    const auto add = [&](int r, int c) {
      rows.push_back(r);
      cols.push_back(c);
    };
    for (int i = 0; i < N; ++i) {
      add(i, iS(i + 1));
      add(i, iS(i));
      add(i, iV(i));
      add(N + i, iV(i + 1));
      add(N + i, iV(i));
      add(N + i, iT(i));
    }
    for (int i = 1; i <= n_gap_; ++i) {
      add(2 * N + i - 1, iS(i));
      add(2 * N + i - 1, iV(i));
    }
    for (int i = 0; i < n_epi_; ++i) {
      add(2 * N + n_gap_ + i, iE(i));
      add(2 * N + n_gap_ + i, iT(i));
      add(2 * N + n_gap_ + i, iV(i));
    }
  }

  void jacobian_values(const double* x, double* val) const override {
    int k = 0;
    for (int i = 0; i < N; ++i) {
      val[k++] = 1.0;
      val[k++] = -1.0;
      val[k++] = -kDt;
      val[k++] = 1.0;
      val[k++] = -1.0;
      val[k++] = -k_torque_;
    }
    for (int i = 1; i <= n_gap_; ++i) {
      val[k++] = 1.0;
      val[k++] = p_.t_gap_s;
    }
    for (int i = 0; i < n_epi_; ++i) {
      val[k++] = 1.0;
      val[k++] = -p_.energy.c1 * x[iV(i)];
      val[k++] = -p_.energy.c1 * x[iT(i)] - p_.energy.c2;
    }
  }

  void hessian_structure(std::vector<int>& rows, std::vector<int>& cols) const override {
    const auto add = [&](int r, int c) {
      rows.push_back(r);
      cols.push_back(c);
    };
    for (int i = 0; i <= N; ++i) {
      add(iV(i), iV(i));
      if (i + 1 <= N) add(iV(i + 1), iV(i));
      if (i + 2 <= N) add(iV(i + 2), iV(i));
    }
    for (int i = 0; i < n_epi_; ++i) {
      add(iT(i), iV(i));
    }
  }

  void hessian_values(const double*, double obj_factor, const double* lambda, double* val) const override {
    int k = 0;
    for (int i = 0; i <= N; ++i) {
      val[k++] = obj_factor * band0_[i];
      if (i + 1 <= N) val[k++] = obj_factor * band1_[i];
      if (i + 2 <= N) val[k++] = obj_factor * band2_[i];
    }
    for (int i = 0; i < n_epi_; ++i) {
      val[k++] = -p_.energy.c1 * lambda[2 * N + n_gap_ + i];  // d2(-c1 T v)/dT dv
    }
  }

 private:
  double v_ref(int i) const { return p_.v_ref_mps.empty() ? p_.v_max_mps : p_.v_ref_mps[static_cast<std::size_t>(i)]; }
  double energy_weight() const { return p_.weights.energy_per_kj * kDt / 1000.0; }

  const LaneKeepingProblem& p_;
  const std::vector<double>& start_;
  const NlpResult* warm_;
  int shift_;
  double k_torque_ = 0.0;
  int n_gap_ = 0;
  int n_epi_ = 0;
  std::vector<double> band0_, band1_, band2_;  // lower band of the constant v-Hessian
};

std::vector<double> cold_start(const LaneKeepingProblem& p) {
  std::vector<double> x(static_cast<std::size_t>(2 * (N + 1) + N + (p.energy_term ? N : 0)), 0.0);
  for (int i = 0; i <= N; ++i) {
    x[iS(i)] = p.s0_m + p.v0_mps * kDt * i;
    x[iV(i)] = p.v0_mps;
  }
  if (p.fix_first_input) {
    x[iT(0)] = first_torque(p);
  }
  for (int i = 0; p.energy_term && i < N; ++i) {
    x[iE(i)] = p.energy.clipped_power_w(x[iT(i)], x[iV(i)]) + 1.0;
  }
  return x;
}

std::vector<double> shifted_start(const LaneKeepingProblem& p, const LaneKeepingSolution& prev, int shift) {
  auto x = cold_start(p);
  const auto at = [](const std::vector<double>& a, int i) {
    return a[static_cast<std::size_t>(std::min<int>(i, static_cast<int>(a.size()) - 1))];
  };
  // The previous torques, shifted, rolled out from the present state: the
  // start satisfies the dynamics and the speed bounds exactly.
  const double k = p.vehicle.speed_gain_mps_per_nm(kDt);
  x[iS(0)] = p.s0_m;
  x[iV(0)] = p.v0_mps;
  for (int i = 0; i < N; ++i) {
    const double t = (i == 0 && p.fix_first_input) ? first_torque(p) : at(prev.torque_nm, i + shift);
    const double v_next = std::clamp(x[iV(i)] + k * t, 0.0, speed_upper_bound(p, i + 1));
    x[iT(i)] = (i == 0 && p.fix_first_input) ? t : (v_next - x[iV(i)]) / k;
    x[iS(i + 1)] = x[iS(i)] + kDt * x[iV(i)];
    x[iV(i + 1)] = v_next;
  }
  for (int i = 0; p.energy_term && i < N; ++i) {
    x[iE(i)] = p.energy.clipped_power_w(x[iT(i)], x[iV(i)]) + 1.0;
  }
  return x;
}

LaneKeepingSolution run(const LaneKeepingProblem& p, const std::vector<double>& start, const NlpSettings& settings,
                        const NlpResult* warm = nullptr, int shift = 0) {
  const LaneKeepingNlp nlp(p, start, warm, shift);
  LaneKeepingSolution sol;
  sol.nlp = solve_nlp(nlp, settings);
  if (sol.nlp.x.empty()) {
    return sol;
  }
  const auto& x = sol.nlp.x;
  for (int i = 0; i <= N; ++i) {
    sol.s_m.push_back(x[static_cast<std::size_t>(iS(i))]);
    sol.v_mps.push_back(x[static_cast<std::size_t>(iV(i))]);
  }
  for (int i = 0; i < N; ++i) {
    sol.torque_nm.push_back(x[static_cast<std::size_t>(iT(i))]);
  }
  return sol;
}

}  // namespace

LaneKeepingSolution LaneKeepingPlanner::solve(const LaneKeepingProblem& problem, int elapsed_steps) {
  if (!previous_ || !previous_->ok() || previous_->nlp.x.size() != cold_start(problem).size()) {
    return solve_cold(problem);
  }
  NlpSettings warm = settings_;
  // The barrier starts near the previous solution's complementarity, a few
  // times the tolerance. bench_planner's two warm sequences (40 solves from 8
  // scenarios, 80 from 16 random starts) took at most 11 and 15 iterations at
  // 3e-6, against 15 and 18 at 1e-4 and 15 and 17 at 1e-6.
  warm.mu_init = 3e-6;
  warm.warm_start = true;
  auto sol = run(problem, shifted_start(problem, *previous_, elapsed_steps), warm, &previous_->nlp, elapsed_steps);
  if (!sol.ok()) {
    sol = run(problem, cold_start(problem), settings_);
  }
  previous_ = sol;
  return sol;
}

LaneKeepingSolution LaneKeepingPlanner::solve_cold(const LaneKeepingProblem& problem) {
  auto sol = run(problem, cold_start(problem), settings_);
  previous_ = sol;
  return sol;
}

std::vector<std::string> check_lane_keeping_plan(const LaneKeepingProblem& p, const LaneKeepingSolution& plan,
                                                 double tol) {
  std::vector<std::string> out;
  const auto fail = [&](const char* what, int i, double value) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s at step %d: %.6g", what, i, value);
    out.emplace_back(buf);
  };
  if (plan.s_m.size() != N + 1 || plan.v_mps.size() != N + 1 || plan.torque_nm.size() != N) {
    out.emplace_back("plan has the wrong length");
    return out;
  }
  const double k = p.vehicle.speed_gain_mps_per_nm(kDt);
  if (std::fabs(plan.s_m[0] - p.s0_m) > tol || std::fabs(plan.v_mps[0] - p.v0_mps) > tol) {
    fail("initial state differs", 0, plan.v_mps[0] - p.v0_mps);
  }
  for (int i = 0; i < N; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double rs = plan.s_m[u + 1] - plan.s_m[u] - kDt * plan.v_mps[u];
    const double rv = plan.v_mps[u + 1] - plan.v_mps[u] - k * plan.torque_nm[u];
    if (std::fabs(rs) > tol) fail("s dynamics residual", i, rs);
    if (std::fabs(rv) > tol) fail("v dynamics residual", i, rv);
    if (plan.torque_nm[u] < p.vehicle.torque_brake_min_nm - tol) fail("torque below T_brake", i, plan.torque_nm[u]);
    if (plan.torque_nm[u] > p.vehicle.torque_motor_max_nm + tol) fail("torque above T_motor", i, plan.torque_nm[u]);
  }
  for (int i = 1; i <= N; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (plan.v_mps[u] < -tol) fail("negative speed", i, plan.v_mps[u]);
    if (plan.v_mps[u] > speed_upper_bound(p, i) + tol) fail("speed above v_max", i, plan.v_mps[u]);
    if (p.front) {
      const double margin = gap_bound(p, i) - (plan.s_m[u] + p.t_gap_s * plan.v_mps[u]);
      if (margin < -tol) fail("front gap violated", i, margin);
    }
  }
  return out;
}

FrontVehiclePrediction stop_line_as_front_vehicle(double stop_line_s_m, double d_safe_m) {
  return FrontVehiclePrediction{stop_line_s_m + d_safe_m, 0.0};
}

std::vector<double> flow_speed_reference(double v_legal_mps, const std::optional<FrontVehiclePrediction>& front,
                                         double ego_s_m, double ego_speed_mps, const FlowSpeedParams& params) {
  std::vector<double> v_ref(static_cast<std::size_t>(N), v_legal_mps);
  if (!front || front->s_m - ego_s_m >= params.follow_range_m || front->speed_mps >= v_legal_mps) {
    return v_ref;
  }
  const double v_front = front->speed_mps;
  const double following_gap_m = params.d_safe_m + params.t_gap_s * v_front;
  const bool both_standing = ego_speed_mps < params.standstill_mps && v_front < params.standstill_mps;
  if (both_standing && front->s_m - ego_s_m < following_gap_m + params.restart_gap_m) {
    std::fill(v_ref.begin(), v_ref.end(), v_front);
    return v_ref;
  }
  double s = ego_s_m;
  for (int i = 0; i < N; ++i) {
    const double beyond_m = std::max(0.0, front->s_m + v_front * kDt * i - s - following_gap_m);
    const double v = std::min(v_legal_mps, std::sqrt(v_front * v_front + 2.0 * params.approach_decel_mps2 * beyond_m));
    v_ref[static_cast<std::size_t>(i)] = v;
    s += kDt * v;
  }
  return v_ref;
}

namespace {

// The speed v that, reached at rate a from v0 and then held, covers d in T:
// slowing, d = v T + (v0 - v)^2 / 2a; speeding up, d = v T - (v - v0)^2 / 2a.
std::optional<double> crawl_speed_mps(double v0_mps, const HeldPoint& held, double a_mps2) {
  const double d = held.distance_m, t = held.clears_in_s;
  if (d <= v0_mps * t) {
    const double b = a_mps2 * t - v0_mps;
    const double disc = b * b - v0_mps * v0_mps + 2.0 * a_mps2 * d;
    return disc < 0.0 ? std::nullopt : std::optional<double>(-b + std::sqrt(disc));
  }
  const double b = v0_mps + a_mps2 * t;
  const double disc = b * b - v0_mps * v0_mps - 2.0 * a_mps2 * d;
  return disc < 0.0 ? std::nullopt : std::optional<double>(b - std::sqrt(disc));
}

}  // namespace

std::optional<std::vector<double>> timed_approach_reference(double v_legal_mps, double ego_speed_mps,
                                                            const HeldPoint& held, const TimedApproachParams& params) {
  if (held.distance_m <= 0.0 || held.clears_in_s <= 0.0 || params.decel_mps2 <= 0.0) {
    return std::nullopt;
  }
  const auto crawl = crawl_speed_mps(ego_speed_mps, held, params.decel_mps2);
  if (!crawl || *crawl < params.min_arrival_speed_mps || *crawl >= v_legal_mps) {
    return std::nullopt;
  }
  // Slower than the crawl already (an approach under way, a queue moving off): up to it, and held.
  std::vector<double> v_ref(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) {
    v_ref[static_cast<std::size_t>(i)] = std::max(*crawl, ego_speed_mps - params.decel_mps2 * kDt * i);
  }
  return v_ref;
}

double plan_energy_j(const EnergyModel& energy, const std::vector<double>& v_mps,
                     const std::vector<double>& torque_nm) {
  double e = 0.0;
  for (std::size_t i = 0; i < torque_nm.size() && i < v_mps.size(); ++i) {
    e += energy.clipped_power_w(torque_nm[i], v_mps[i]) * kDt;
  }
  return e;
}

}  // namespace vil::planner
