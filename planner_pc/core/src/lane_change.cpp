#include "vil/planner/lane_change.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace vil::planner {

namespace {

constexpr int N = kHorizonSteps;
constexpr double kDt = kHorizonDt_s;
constexpr double kInf = 1e20;
constexpr double kTorqueScale = 1e-3;  // Nm -> kNm
constexpr double kHalfPi = 1.5707963267948966;

enum State { kS = 0, kV = 1, kEy = 2, kEpsi = 3 };
enum Input { kT = 0, kKappa = 1 };

int ix(int i, int j) {
  return 4 * i + j;
}
int iu(int i, int j) {
  return 4 * (N + 1) + 2 * i + j;
}
// The duals of the k-th kept (vehicle, step) pair of the OBCA constraints.
int il(int k, int f) {
  return 4 * (N + 1) + 2 * N + 4 * k + f;
}
int num_lc_variables(int obca_pairs) {
  return 4 * (N + 1) + 2 * N + 4 * obca_pairs;
}

struct Rect {
  double s_lo, s_hi, y_lo, y_hi;
};

}  // namespace

double predicted_s_m(const SurroundingVehicleState& v, double t_s) {
  if (v.accel_mps2 > 0.0 && v.speed_cap_mps > v.speed_mps) {
    const double t = std::min(t_s, (v.speed_cap_mps - v.speed_mps) / v.accel_mps2);
    return v.s_m + v.speed_mps * t + 0.5 * v.accel_mps2 * t * t + v.speed_cap_mps * (t_s - t);
  }
  if (v.accel_mps2 >= 0.0 || v.speed_mps <= 0.0) {
    return v.s_m + v.speed_mps * t_s;
  }
  const double t = std::min(t_s, v.speed_mps / -v.accel_mps2);
  return v.s_m + v.speed_mps * t + 0.5 * v.accel_mps2 * t * t;
}

namespace {

Rect rect_of(const LaneChangeProblem& p, int m, int i) {
  const auto& v = p.vehicles[static_cast<std::size_t>(m)];
  const double sc = predicted_s_m(v, kDt * i);
  const double hl = 0.5 * (v.length_m + p.ego_length_m) + p.enlarge_long_m;
  const double hw = 0.5 * (v.width_m + p.ego_width_m) + p.enlarge_lat_m;
  return {sc - hl, sc + hl, v.e_y_m - hw, v.e_y_m + hw};
}

// Where the NLP's bounds let the ego be at each step: s from the speed and
// torque bounds (after the fixed first input), e_y within the road.
struct Reach {
  std::vector<double> s_lo, s_hi;
  double y_lo, y_hi;
};

double torque_gain(const LaneChangeProblem& p) {
  return p.vehicle.speed_gain_mps_per_nm(kDt);
}

// The first input is the one being applied. No rolling backwards at
// standstill under a held brake torque.
double fixed_first_torque(const LaneChangeProblem& p) {
  return std::max(std::clamp(p.torque0_nm, p.vehicle.torque_brake_min_nm, p.vehicle.torque_motor_max_nm),
                  -p.v0_mps / torque_gain(p));
}

Reach reach_of(const LaneChangeProblem& p) {
  const double k = torque_gain(p);
  const double v_hi = std::max(p.v_max_mps, p.v0_mps);
  const double t0 = fixed_first_torque(p);
  const double cos_min = std::cos(std::max(p.e_psi_bound_rad, std::fabs(p.e_psi0_rad)));
  Reach r{std::vector<double>(N + 1, p.s0_m), std::vector<double>(N + 1, p.s0_m), std::min(p.e_y_min_m, p.e_y0_m),
          std::max(p.e_y_max_m, p.e_y0_m)};
  double v_lo = p.v0_mps, v_up = p.v0_mps;
  for (int i = 0; i < N; ++i) {
    r.s_lo[i + 1] = r.s_lo[i] + kDt * std::min(v_lo * cos_min, v_up * cos_min);  // cos_min < 0 past pi/2
    r.s_hi[i + 1] = r.s_hi[i] + kDt * v_up;
    v_lo = std::max(0.0, v_lo + k * (i == 0 ? t0 : p.vehicle.torque_brake_min_nm));
    v_up = std::clamp(v_up + k * (i == 0 ? t0 : p.vehicle.torque_motor_max_nm), 0.0, v_hi);
  }
  return r;
}

struct ObcaPair {
  int m, i;
};

// The (vehicle, step) pairs whose rectangle comes within d_min of where the
// ego can be: for every other pair the constraint holds at every point the
// bounds allow, so leaving it out changes neither the feasible set nor the
// solution, only the size of the problem.
std::vector<ObcaPair> obca_pairs(const LaneChangeProblem& p) {
  const Reach reach = reach_of(p);
  constexpr double kSlack_m = 0.1;
  std::vector<ObcaPair> pairs;
  for (int m = 0; m < static_cast<int>(p.vehicles.size()); ++m) {
    for (int i = 1; i <= N; ++i) {
      const Rect r = rect_of(p, m, i);
      const double ds = std::max({r.s_lo - reach.s_hi[i], 0.0, reach.s_lo[i] - r.s_hi});
      const double dy = std::max({r.y_lo - reach.y_hi, 0.0, reach.y_lo - r.y_hi});
      if (std::hypot(ds, dy) <= p.d_min_m + kSlack_m) {
        pairs.push_back({m, i});
      }
    }
  }
  return pairs;
}

// A weighted square w (sum c_k z_k + offset)^2 of the objective.
struct Square {
  int idx[3];
  double coef[3];
  int n;
  double offset;
  double weight;
};

class LaneChangeNlp final : public NlpProblem {
 public:
  LaneChangeNlp(const LaneChangeProblem& p, std::vector<ObcaPair> pairs, std::vector<double> start)
      : p_(p), pairs_(std::move(pairs)), start_(std::move(start)) {
    k_pairs_ = static_cast<int>(pairs_.size());
    k_torque_ = torque_gain(p);
    const auto& w = p.weights;
    for (int i = 0; i + 2 <= N; ++i)
      squares_.push_back({{ix(i, kV), ix(i + 1, kV), ix(i + 2, kV)}, {1, -2, 1}, 3, 0, w.smooth_v});
    for (int i = 0; i < N; ++i) squares_.push_back({{ix(i, kV), ix(i + 1, kV), 0}, {1, -1, 0}, 2, 0, w.smooth_v});
    for (int i = 0; i + 2 < N; ++i)
      squares_.push_back({{iu(i, kKappa), iu(i + 1, kKappa), iu(i + 2, kKappa)}, {1, -2, 1}, 3, 0, w.smooth_kappa2});
    for (int i = 0; i + 1 < N; ++i)
      squares_.push_back({{iu(i, kKappa), iu(i + 1, kKappa), 0}, {1, -1, 0}, 2, 0, w.smooth_kappa1});
    squares_.push_back({{ix(N, kEy), 0, 0}, {1, 0, 0}, 1, -p.y_target_m, w.terminal_y});
    squares_.push_back({{ix(N, kEpsi), 0, 0}, {1, 0, 0}, 1, 0.0, w.terminal_psi});
    // Hessian structure: unique lower-triangle slots for whatever the terms emit.
    std::map<std::pair<int, int>, int> slots;
    std::vector<double> zeros(static_cast<std::size_t>(num_variables()), 0.0);
    std::vector<double> lam(static_cast<std::size_t>(num_constraints()), 0.0);
    hessian_terms(zeros.data(), 1.0, lam.data(), [&](int r, int c, double) {
      const auto key = std::make_pair(std::max(r, c), std::min(r, c));
      auto it = slots.find(key);
      if (it == slots.end()) {
        it = slots.emplace(key, static_cast<int>(slots.size())).first;
        hess_rows_.push_back(key.first);
        hess_cols_.push_back(key.second);
      }
      emit_slot_.push_back(it->second);
    });
  }

  int num_variables() const override { return num_lc_variables(k_pairs_); }
  int num_constraints() const override { return 5 * N + 2 * k_pairs_; }

  void bounds(double* xl, double* xu, double* gl, double* gu) const override {
    const double v_hi = std::max(p_.v_max_mps, p_.v0_mps);
    const double y_lo = std::min(p_.e_y_min_m, p_.e_y0_m), y_hi = std::max(p_.e_y_max_m, p_.e_y0_m);
    const double psi = std::max(p_.e_psi_bound_rad, std::fabs(p_.e_psi0_rad));
    for (int i = 0; i <= N; ++i) {
      set(xl, xu, ix(i, kS), -kInf, kInf);
      set(xl, xu, ix(i, kV), 0.0, v_hi);
      set(xl, xu, ix(i, kEy), y_lo, y_hi);
      set(xl, xu, ix(i, kEpsi), -psi, psi);
    }
    set(xl, xu, ix(0, kS), p_.s0_m, p_.s0_m);
    set(xl, xu, ix(0, kV), p_.v0_mps, p_.v0_mps);
    set(xl, xu, ix(0, kEy), p_.e_y0_m, p_.e_y0_m);
    set(xl, xu, ix(0, kEpsi), p_.e_psi0_rad, p_.e_psi0_rad);
    // Terminal set.
    set(xl, xu, ix(N, kEy), std::max(y_lo, p_.y_target_m - p_.terminal_y_tol_m),
        std::min(y_hi, p_.y_target_m + p_.terminal_y_tol_m));
    set(xl, xu, ix(N, kEpsi), -p_.terminal_psi_tol_rad, p_.terminal_psi_tol_rad);
    set(xl, xu, ix(N, kS), p_.free_space.s_min_m, p_.free_space.s_max_m);
    for (int i = 0; i < N; ++i) {
      set(xl, xu, iu(i, kT), p_.vehicle.torque_brake_min_nm, p_.vehicle.torque_motor_max_nm);
      set(xl, xu, iu(i, kKappa), -p_.kappa_bound_1pm, p_.kappa_bound_1pm);
    }
    const double t0 = fixed_first_torque(p_);
    const double k0 = std::clamp(p_.kappa0_1pm, -p_.kappa_bound_1pm, p_.kappa_bound_1pm);
    set(xl, xu, iu(0, kT), t0, t0);
    set(xl, xu, iu(0, kKappa), k0, k0);
    for (int k = 0; k < k_pairs_; ++k)
      for (int f = 0; f < 4; ++f) set(xl, xu, il(k, f), 0.0, kInf);
    for (int r = 0; r < 4 * N; ++r) set(gl, gu, r, 0.0, 0.0);
    for (int i = 0; i < N; ++i) set(gl, gu, 4 * N + i, -p_.lateral_accel_bound_mps2, p_.lateral_accel_bound_mps2);
    for (int k = 0; k < k_pairs_; ++k) {
      set(gl, gu, obca_row(k), p_.d_min_m, kInf);
      set(gl, gu, obca_row(k) + 1, -kInf, 1.0);
    }
  }

  void starting_point(double* x) const override { std::copy(start_.begin(), start_.end(), x); }

  // Torques are thousands of Nm against metres, m/s and radians: solved in kNm.
  bool scaling(double* xs, double* gs) const override {
    std::fill(xs, xs + num_variables(), 1.0);
    std::fill(gs, gs + num_constraints(), 1.0);
    for (int i = 0; i < N; ++i) {
      xs[iu(i, kT)] = kTorqueScale;
    }
    return true;
  }

  double objective(const double* x) const override {
    double j = 0.0;
    for (const auto& q : squares_) {
      const double r = residual(q, x);
      j += q.weight * r * r;
    }
    return j;
  }

  void objective_gradient(const double* x, double* g) const override {
    std::fill(g, g + num_variables(), 0.0);
    for (const auto& q : squares_) {
      const double r = residual(q, x);
      for (int k = 0; k < q.n; ++k) g[q.idx[k]] += 2.0 * q.weight * r * q.coef[k];
    }
  }

  void constraints(const double* x, double* g) const override {
    for (int i = 0; i < N; ++i) {
      const double v = x[ix(i, kV)], e = x[ix(i, kEpsi)], kap = x[iu(i, kKappa)];
      const double c = std::cos(e), s = std::sin(e);
      g[4 * i + kS] = x[ix(i + 1, kS)] - x[ix(i, kS)] - kDt * v * c;
      g[4 * i + kV] = x[ix(i + 1, kV)] - v - k_torque_ * x[iu(i, kT)];
      g[4 * i + kEy] = x[ix(i + 1, kEy)] - x[ix(i, kEy)] - kDt * v * s;
      g[4 * i + kEpsi] = x[ix(i + 1, kEpsi)] - e - kDt * v * c * (kap - p_.kappa_road_1pm);
      g[4 * N + i] = v * v * kap;
    }
    for (int k = 0; k < k_pairs_; ++k) {
      const int i = pairs_[static_cast<std::size_t>(k)].i;
      const Rect r = rect_of(p_, pairs_[static_cast<std::size_t>(k)].m, i);
      const double* l = x + il(k, 0);
      const double s = x[ix(i, kS)], y = x[ix(i, kEy)];
      g[obca_row(k)] = l[0] * (s - r.s_hi) + l[1] * (r.s_lo - s) + l[2] * (y - r.y_hi) + l[3] * (r.y_lo - y);
      g[obca_row(k) + 1] = (l[0] - l[1]) * (l[0] - l[1]) + (l[2] - l[3]) * (l[2] - l[3]);
    }
  }

  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const override {
    std::vector<double> zeros(static_cast<std::size_t>(num_variables()), 0.0);
    jacobian_terms(zeros.data(), [&](int r, int c, double) {
      rows.push_back(r);
      cols.push_back(c);
    });
  }

  void jacobian_values(const double* x, double* values) const override {
    int k = 0;
    jacobian_terms(x, [&](int, int, double v) { values[k++] = v; });
  }

  void hessian_structure(std::vector<int>& rows, std::vector<int>& cols) const override {
    rows = hess_rows_;
    cols = hess_cols_;
  }

  void hessian_values(const double* x, double obj, const double* lambda, double* values) const override {
    std::fill(values, values + hess_rows_.size(), 0.0);
    std::size_t k = 0;
    hessian_terms(x, obj, lambda, [&](int, int, double v) { values[emit_slot_[k++]] += v; });
  }

 private:
  static void set(double* lo, double* hi, int i, double l, double h) {
    lo[i] = l;
    hi[i] = h;
  }
  static int obca_row(int k) { return 5 * N + 2 * k; }
  static double residual(const Square& q, const double* x) {
    double r = q.offset;
    for (int k = 0; k < q.n; ++k) r += q.coef[k] * x[q.idx[k]];
    return r;
  }

  template <class Emit>
  void jacobian_terms(const double* x, Emit&& emit) const {
    for (int i = 0; i < N; ++i) {
      const double v = x[ix(i, kV)], e = x[ix(i, kEpsi)], kap = x[iu(i, kKappa)] - p_.kappa_road_1pm;
      const double c = std::cos(e), s = std::sin(e);
      int r = 4 * i + kS;
      emit(r, ix(i + 1, kS), 1.0);
      emit(r, ix(i, kS), -1.0);
      emit(r, ix(i, kV), -kDt * c);
      emit(r, ix(i, kEpsi), kDt * v * s);
      r = 4 * i + kV;
      emit(r, ix(i + 1, kV), 1.0);
      emit(r, ix(i, kV), -1.0);
      emit(r, iu(i, kT), -k_torque_);
      r = 4 * i + kEy;
      emit(r, ix(i + 1, kEy), 1.0);
      emit(r, ix(i, kEy), -1.0);
      emit(r, ix(i, kV), -kDt * s);
      emit(r, ix(i, kEpsi), -kDt * v * c);
      r = 4 * i + kEpsi;
      emit(r, ix(i + 1, kEpsi), 1.0);
      emit(r, ix(i, kEpsi), -1.0 + kDt * v * s * kap);
      emit(r, ix(i, kV), -kDt * c * kap);
      emit(r, iu(i, kKappa), -kDt * v * c);
      r = 4 * N + i;
      emit(r, ix(i, kV), 2.0 * v * x[iu(i, kKappa)]);
      emit(r, iu(i, kKappa), v * v);
    }
    for (int k = 0; k < k_pairs_; ++k) {
      const int i = pairs_[static_cast<std::size_t>(k)].i;
      const Rect rc = rect_of(p_, pairs_[static_cast<std::size_t>(k)].m, i);
      const double* l = x + il(k, 0);
      const double s = x[ix(i, kS)], y = x[ix(i, kEy)];
      const int r = obca_row(k);
      emit(r, ix(i, kS), l[0] - l[1]);
      emit(r, ix(i, kEy), l[2] - l[3]);
      emit(r, il(k, 0), s - rc.s_hi);
      emit(r, il(k, 1), rc.s_lo - s);
      emit(r, il(k, 2), y - rc.y_hi);
      emit(r, il(k, 3), rc.y_lo - y);
      emit(r + 1, il(k, 0), 2.0 * (l[0] - l[1]));
      emit(r + 1, il(k, 1), -2.0 * (l[0] - l[1]));
      emit(r + 1, il(k, 2), 2.0 * (l[2] - l[3]));
      emit(r + 1, il(k, 3), -2.0 * (l[2] - l[3]));
    }
  }

  template <class Emit>
  void hessian_terms(const double* x, double obj, const double* lambda, Emit&& emit) const {
    for (const auto& q : squares_) {
      for (int a = 0; a < q.n; ++a) {
        for (int b = 0; b <= a; ++b) {
          emit(q.idx[a], q.idx[b], obj * 2.0 * q.weight * q.coef[a] * q.coef[b]);
        }
      }
    }
    for (int i = 0; i < N; ++i) {
      const double v = x[ix(i, kV)], e = x[ix(i, kEpsi)], kap = x[iu(i, kKappa)];
      const double w = kap - p_.kappa_road_1pm;
      const double c = std::cos(e), s = std::sin(e);
      const double ls = lambda[4 * i + kS], ly = lambda[4 * i + kEy], lp = lambda[4 * i + kEpsi];
      const double la = lambda[4 * N + i];
      // s+: -dt v cos e          ey+: -dt v sin e          epsi+: -dt v cos(e) w
      emit(ix(i, kEpsi), ix(i, kV), ls * kDt * s - ly * kDt * c + lp * kDt * s * w);
      emit(ix(i, kEpsi), ix(i, kEpsi), ls * kDt * v * c + ly * kDt * v * s + lp * kDt * v * c * w);
      emit(iu(i, kKappa), ix(i, kV), -lp * kDt * c + la * 2.0 * v);
      emit(iu(i, kKappa), ix(i, kEpsi), lp * kDt * v * s);
      emit(ix(i, kV), ix(i, kV), la * 2.0 * kap);  // v^2 kappa
    }
    for (int k = 0; k < k_pairs_; ++k) {
      const int i = pairs_[static_cast<std::size_t>(k)].i;
      const double ld = lambda[obca_row(k)], ln = lambda[obca_row(k) + 1];
      emit(il(k, 0), ix(i, kS), ld);
      emit(il(k, 1), ix(i, kS), -ld);
      emit(il(k, 2), ix(i, kEy), ld);
      emit(il(k, 3), ix(i, kEy), -ld);
      for (int face = 0; face < 2; ++face) {
        const int a = il(k, 2 * face), b = il(k, 2 * face + 1);
        emit(a, a, 2.0 * ln);
        emit(b, a, -2.0 * ln);
        emit(b, b, 2.0 * ln);
      }
    }
  }

  const LaneChangeProblem& p_;
  std::vector<ObcaPair> pairs_;
  std::vector<double> start_;
  int k_pairs_ = 0;
  double k_torque_ = 0.0;
  std::vector<Square> squares_;
  std::vector<int> hess_rows_, hess_cols_, emit_slot_;
};

// Initial guess: constant speed, a smooth (cubic) shift to the target lane,
// and for each vehicle and step the dual of the rectangle face the point is
// farthest outside of.
std::vector<double> initial_guess(const LaneChangeProblem& p, const std::vector<ObcaPair>& pairs) {
  std::vector<double> x(static_cast<std::size_t>(num_lc_variables(static_cast<int>(pairs.size()))), 0.0);
  double s = p.s0_m;
  double v = p.v0_mps;
  if (p.free_space.s_min_m > -1e8 || p.free_space.s_max_m < 1e8) {
    const double s_end = std::clamp(p.s0_m + p.v0_mps * N * kDt, p.free_space.s_min_m, p.free_space.s_max_m);
    v = std::clamp((s_end - p.s0_m) / (N * kDt), 0.0, p.v_max_mps);
  }
  for (int i = 0; i <= N; ++i) {
    const double t = static_cast<double>(i) / N;
    const double shape = t * t * (3.0 - 2.0 * t);
    x[static_cast<std::size_t>(ix(i, kS))] = s;
    x[static_cast<std::size_t>(ix(i, kV))] = i == 0 ? p.v0_mps : v;
    x[static_cast<std::size_t>(ix(i, kEy))] = p.e_y0_m + (p.y_target_m - p.e_y0_m) * shape;
    x[static_cast<std::size_t>(ix(i, kEpsi))] = i == 0 ? p.e_psi0_rad : 0.0;
    s += (i == 0 ? p.v0_mps : v) * kDt;
  }
  x[static_cast<std::size_t>(iu(0, kT))] = p.torque0_nm;
  x[static_cast<std::size_t>(iu(0, kKappa))] = p.kappa0_1pm;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const int i = pairs[k].i;
    const Rect r = rect_of(p, pairs[k].m, i);
    const double ps = x[static_cast<std::size_t>(ix(i, kS))], py = x[static_cast<std::size_t>(ix(i, kEy))];
    const double out[4] = {ps - r.s_hi, r.s_lo - ps, py - r.y_hi, r.y_lo - py};
    const int face = static_cast<int>(std::max_element(out, out + 4) - out);
    x[static_cast<std::size_t>(il(static_cast<int>(k), face))] = 1.0;
  }
  return x;
}

}  // namespace

double distance_to_vehicle_m(const LaneChangeProblem& p, int m, int i, double s_m, double e_y_m) {
  const Rect r = rect_of(p, m, i);
  const double ds = std::max({r.s_lo - s_m, 0.0, s_m - r.s_hi});
  const double dy = std::max({r.y_lo - e_y_m, 0.0, e_y_m - r.y_hi});
  return std::hypot(ds, dy);
}

// Where the ego can be t_s from now within the comfort limits: braking to a
// stop, or accelerating up to v_max.
double comfort_reach_lo_m(const LaneChangeProblem& p, double t_s) {
  const double t = std::min(t_s, p.v0_mps / p.gap_decel_max_mps2);
  return p.s0_m + p.v0_mps * t - 0.5 * p.gap_decel_max_mps2 * t * t;
}
double comfort_reach_hi_m(const LaneChangeProblem& p, double t_s) {
  const double t_up = std::clamp((p.v_max_mps - p.v0_mps) / p.gap_accel_max_mps2, 0.0, t_s);
  return p.s0_m + p.v0_mps * t_s + p.gap_accel_max_mps2 * t_up * (t_s - 0.5 * t_up);
}

// The nearest vehicles ahead of and behind the ego in its own lane (-1: none).
std::pair<int, int> own_lane_neighbours(const LaneChangeProblem& p, double half_width) {
  int front = -1, rear = -1;
  const auto s_of = [&](int k) { return p.vehicles[static_cast<std::size_t>(k)].s_m; };
  for (int m = 0; m < static_cast<int>(p.vehicles.size()); ++m) {
    const auto& v = p.vehicles[static_cast<std::size_t>(m)];
    if (std::fabs(v.e_y_m) > half_width) continue;
    if (v.s_m > p.s0_m && (front < 0 || v.s_m < s_of(front))) front = m;
    if (v.s_m <= p.s0_m && (rear < 0 || v.s_m > s_of(rear))) rear = m;
  }
  return {front, rear};
}

// A gap behind a target-lane vehicle that is behind the ego now, or ahead of
// one that is ahead of it, is reached by dropping back behind that vehicle,
// or overtaking it, in the ego's own lane: within the comfort limits and
// between the own lane's neighbours. That takes a window that stays open
// while the ego crosses the band in which it is within d_min of both lanes'
// rectangles, no faster than its heading bound lets it.
bool reachable_from_own_lane(const LaneChangeProblem& p, const FreeSpace& fs, double half_width) {
  const auto at = [&](int m) { return p.vehicles[static_cast<std::size_t>(m)].s_m; };
  const bool overtakes = fs.rear_vehicle >= 0 && at(fs.rear_vehicle) > p.s0_m;
  const bool drops_back = fs.front_vehicle >= 0 && at(fs.front_vehicle) < p.s0_m;
  // A re-plan with the ego's centre in the target lane already has nothing left to pass.
  if ((!overtakes && !drops_back) || std::fabs(p.y_target_m) < half_width) return true;
  const auto [own_front, own_rear] = own_lane_neighbours(p, half_width);
  const Rect target = rect_of(p, overtakes ? fs.rear_vehicle : fs.front_vehicle, 0);
  const double band_m = target.y_hi - target.y_lo + 2.0 * p.d_min_m - std::fabs(p.y_target_m);
  const double lateral_mps = std::max(p.v0_mps, 1.0) * std::sin(std::min(p.e_psi_bound_rad, kHalfPi));
  const int crossing_steps = std::max(1, static_cast<int>(std::ceil(std::max(0.0, band_m) / lateral_mps / kDt)));
  int open = 0;
  for (int i = 1; i <= N && open < crossing_steps; ++i) {
    double lower_m = comfort_reach_lo_m(p, i * kDt), upper_m = comfort_reach_hi_m(p, i * kDt);
    if (own_front >= 0) upper_m = std::min(upper_m, rect_of(p, own_front, i).s_lo - p.d_min_m);
    if (own_rear >= 0) lower_m = std::max(lower_m, rect_of(p, own_rear, i).s_hi + p.d_min_m);
    if (overtakes) lower_m = std::max(lower_m, rect_of(p, fs.rear_vehicle, i).s_hi + p.d_min_m);
    if (drops_back) upper_m = std::min(upper_m, rect_of(p, fs.front_vehicle, i).s_lo - p.d_min_m);
    open = lower_m < upper_m ? open + 1 : 0;
  }
  return open >= crossing_steps;
}

std::optional<FreeSpace> select_free_space(const LaneChangeProblem& p, double half_width, double ego_length_m) {
  struct Slot {
    double s;
    double half;
    int index;
  };
  std::vector<Slot> lane;
  for (int m = 0; m < static_cast<int>(p.vehicles.size()); ++m) {
    const auto& v = p.vehicles[static_cast<std::size_t>(m)];
    if (std::fabs(v.e_y_m - p.y_target_m) <= half_width) {
      lane.push_back({predicted_s_m(v, N * kDt), 0.5 * v.length_m + p.enlarge_long_m + p.d_min_m, m});
    }
  }
  std::sort(lane.begin(), lane.end(), [](const Slot& a, const Slot& b) { return a.s < b.s; });
  // Reachable s_N: braking to a stop at the comfort deceleration .. accelerating to v_max.
  const double reach_lo = comfort_reach_lo_m(p, N * kDt);
  const double reach_hi = comfort_reach_hi_m(p, N * kDt);
  const double ego_half = 0.5 * ego_length_m;
  const double want = p.s0_m + p.v0_mps * N * kDt;
  std::optional<FreeSpace> best;
  double best_cost = 0.0;
  for (std::size_t g = 0; g <= lane.size(); ++g) {
    FreeSpace fs;
    if (g > 0) {
      fs.s_min_m = lane[g - 1].s + lane[g - 1].half + ego_half;
      fs.rear_vehicle = lane[g - 1].index;
    }
    if (g < lane.size()) {
      fs.s_max_m = lane[g].s - lane[g].half - ego_half;
      fs.front_vehicle = lane[g].index;
    }
    fs.s_min_m = std::max(fs.s_min_m, reach_lo);
    fs.s_max_m = std::min(fs.s_max_m, reach_hi);
    if (fs.s_max_m <= fs.s_min_m || !reachable_from_own_lane(p, fs, half_width)) {
      continue;
    }
    // Distance from the constant-speed end point to the admissible interval; behind preferred on ties.
    const double cost = std::max({fs.s_min_m - want, 0.0, want - fs.s_max_m}) + (fs.s_max_m < want ? 0.0 : 1e-6);
    if (!best || cost < best_cost) {
      best = fs;
      best_cost = cost;
    }
  }
  return best;
}

double rear_gap_needed_m(double ego_speed_mps, double rear_speed_mps, const RearGapRule& rule) {
  const double closing_mps = std::max(0.0, rear_speed_mps - ego_speed_mps);
  return closing_mps * rule.reaction_s + closing_mps * closing_mps / (2.0 * rule.decel_mps2) +
         ego_speed_mps * rule.time_gap_s;
}

std::optional<double> rear_gap_short_m(const LaneChangeProblem& p, const FreeSpace& fs, const RearGapRule& rule) {
  if (fs.rear_vehicle < 0) return std::nullopt;
  const auto& rear = p.vehicles[static_cast<std::size_t>(fs.rear_vehicle)];
  if (rear.s_m >= p.s0_m) return std::nullopt;
  const double gap_m = (p.s0_m - 0.5 * p.ego_length_m) - (rear.s_m + 0.5 * rear.length_m);
  if (gap_m >= rear_gap_needed_m(p.v0_mps, rear.speed_mps, rule)) return std::nullopt;
  return gap_m;
}

namespace {

struct GapBounds {
  double lo_m, hi_m;
};

// Where the ego's s may be at t_s to stand between vehicles `rear` and `front` (-1: none) with the OBCA margins.
GapBounds between(const LaneChangeProblem& p, int rear, int front, double t_s) {
  const auto reach = [&](int m) {
    const auto& v = p.vehicles[static_cast<std::size_t>(m)];
    return 0.5 * (v.length_m + p.ego_length_m) + p.enlarge_long_m + p.d_min_m;
  };
  const auto at = [&](int m) { return predicted_s_m(p.vehicles[static_cast<std::size_t>(m)], t_s); };
  return {rear >= 0 ? at(rear) + reach(rear) : -kInf, front >= 0 ? at(front) - reach(front) : kInf};
}

std::vector<int> target_lane_vehicles(const LaneChangeProblem& p, double half_width, double t_s) {
  std::vector<int> lane;
  for (int m = 0; m < static_cast<int>(p.vehicles.size()); ++m) {
    if (std::fabs(p.vehicles[static_cast<std::size_t>(m)].e_y_m - p.y_target_m) <= half_width) lane.push_back(m);
  }
  const auto at = [&](int m) { return predicted_s_m(p.vehicles[static_cast<std::size_t>(m)], t_s); };
  std::sort(lane.begin(), lane.end(), [&](int a, int b) { return at(a) < at(b); });
  return lane;
}

// The gap among `lane` (sorted) that admits the ego's s at t_s, nearest `want_m`, behind on ties.
std::optional<GapApproach> open_gap_at(const LaneChangeProblem& p, const std::vector<int>& lane, GapBounds own,
                                       double t_s, double want_m) {
  std::optional<GapApproach> best;
  double best_cost = 0.0;
  for (std::size_t g = 0; g <= lane.size(); ++g) {
    const int rear = g > 0 ? lane[g - 1] : -1;
    const int front = g < lane.size() ? lane[g] : -1;
    const auto gap = between(p, rear, front, t_s);
    const double lo = std::max(gap.lo_m, own.lo_m), hi = std::min(gap.hi_m, own.hi_m);
    if (hi <= lo) continue;
    const double cost = std::max({lo - want_m, 0.0, want_m - hi}) + (hi < want_m ? 0.0 : 1e-6);
    if (!best || cost < best_cost) {
      best = GapApproach{t_s, 0.5 * (lo + hi), rear, front};
      best_cost = cost;
    }
  }
  return best;
}

}  // namespace

std::optional<GapApproach> reach_gap(const LaneChangeProblem& p, double half_width, const GapApproachLimits& limits) {
  const auto [own_front, own_rear] = own_lane_neighbours(p, half_width);
  for (double t = N * kDt + limits.step_s; t <= limits.lookahead_s + 1e-9; t += limits.step_s) {
    auto own = between(p, own_rear, own_front, t);
    own.lo_m = std::max({own.lo_m, comfort_reach_lo_m(p, t), p.s0_m + limits.min_speed_mps * t});
    own.hi_m = std::min({own.hi_m, comfort_reach_hi_m(p, t), limits.last_s_m});
    if (own.hi_m <= own.lo_m) continue;
    if (auto gap = open_gap_at(p, target_lane_vehicles(p, half_width, t), own, t, p.s0_m + p.v0_mps * t)) return gap;
  }
  return std::nullopt;
}

std::vector<double> gap_approach_reference(const LaneChangeProblem& p, const GapApproach& gap) {
  const double T = gap.beside_in_s, D = gap.beside_s_m - p.s0_m;
  const auto covered_m = [&](double v_hold) {
    const double rate = v_hold > p.v0_mps ? p.gap_accel_max_mps2 : p.gap_decel_max_mps2;
    const double ramp_s = std::min(T, std::fabs(v_hold - p.v0_mps) / rate);
    return 0.5 * (p.v0_mps + v_hold) * ramp_s + v_hold * (T - ramp_s);
  };
  double lo = 0.0, hi = p.v_max_mps;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    (covered_m(mid) < D ? lo : hi) = mid;
  }
  const double v_hold = 0.5 * (lo + hi);
  const double rate = v_hold > p.v0_mps ? p.gap_accel_max_mps2 : p.gap_decel_max_mps2;
  std::vector<double> ref;
  for (int i = 0; i < N; ++i) {
    const double step = std::min(rate * i * kDt, std::fabs(v_hold - p.v0_mps));
    ref.push_back(v_hold > p.v0_mps ? p.v0_mps + step : p.v0_mps - step);
  }
  return ref;
}

LaneChangeSolution solve_lane_change(const LaneChangeProblem& problem, const NlpSettings& settings) {
  auto pairs = obca_pairs(problem);
  LaneChangeSolution sol;
  sol.obca_pairs = static_cast<int>(pairs.size());
  auto start = initial_guess(problem, pairs);
  const LaneChangeNlp nlp(problem, std::move(pairs), std::move(start));
  sol.nlp = solve_nlp(nlp, settings);
  if (sol.nlp.x.empty()) {
    return sol;
  }
  const auto& x = sol.nlp.x;
  const auto at = [&](int k) { return x[static_cast<std::size_t>(k)]; };
  for (int i = 0; i <= N; ++i) {
    sol.s_m.push_back(at(ix(i, kS)));
    sol.v_mps.push_back(at(ix(i, kV)));
    sol.e_y_m.push_back(at(ix(i, kEy)));
    sol.e_psi_rad.push_back(at(ix(i, kEpsi)));
  }
  for (int i = 0; i < N; ++i) {
    sol.torque_nm.push_back(at(iu(i, kT)));
    sol.kappa_1pm.push_back(at(iu(i, kKappa)));
  }
  return sol;
}

std::vector<std::string> check_lane_change_plan(const LaneChangeProblem& p, const LaneChangeSolution& plan,
                                                double tol) {
  std::vector<std::string> out;
  const auto fail = [&](const char* what, int i, double value) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s at step %d: %.6g", what, i, value);
    out.emplace_back(buf);
  };
  if (plan.s_m.size() != N + 1 || plan.kappa_1pm.size() != N) {
    out.emplace_back("plan has the wrong length");
    return out;
  }
  const double k = torque_gain(p);
  for (int i = 0; i < N; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double v = plan.v_mps[u], e = plan.e_psi_rad[u], kap = plan.kappa_1pm[u];
    const double rs = plan.s_m[u + 1] - plan.s_m[u] - kDt * v * std::cos(e);
    const double rv = plan.v_mps[u + 1] - v - k * plan.torque_nm[u];
    const double ry = plan.e_y_m[u + 1] - plan.e_y_m[u] - kDt * v * std::sin(e);
    const double rp = plan.e_psi_rad[u + 1] - e - kDt * v * std::cos(e) * (kap - p.kappa_road_1pm);
    for (const double r : {rs, rv, ry, rp}) {
      if (std::fabs(r) > tol) fail("dynamics residual", i, r);
    }
    if (std::fabs(kap) > p.kappa_bound_1pm + tol) fail("|kappa| above bound", i, kap);
    if (std::fabs(v * v * kap) > p.lateral_accel_bound_mps2 + tol) fail("|v^2 kappa| above bound", i, v * v * kap);
    if (plan.torque_nm[u] < p.vehicle.torque_brake_min_nm - tol ||
        plan.torque_nm[u] > p.vehicle.torque_motor_max_nm + tol)
      fail("torque out of bounds", i, plan.torque_nm[u]);
  }
  for (int i = 1; i <= N; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (plan.v_mps[u] < -tol || plan.v_mps[u] > std::max(p.v_max_mps, p.v0_mps) + tol) fail("speed", i, plan.v_mps[u]);
    if (plan.e_y_m[u] < p.e_y_min_m - tol || plan.e_y_m[u] > p.e_y_max_m + tol) fail("off the road", i, plan.e_y_m[u]);
    if (std::fabs(plan.e_psi_rad[u]) > p.e_psi_bound_rad + tol) fail("|e_psi| above bound", i, plan.e_psi_rad[u]);
    for (int m = 0; m < static_cast<int>(p.vehicles.size()); ++m) {
      const double d = distance_to_vehicle_m(p, m, i, plan.s_m[u], plan.e_y_m[u]);
      if (d < p.d_min_m - tol) fail("closer than d_min to a vehicle", i, d);
    }
  }
  if (std::fabs(plan.e_y_m[N] - p.y_target_m) > p.terminal_y_tol_m + tol) fail("terminal e_y", N, plan.e_y_m[N]);
  if (std::fabs(plan.e_psi_rad[N]) > p.terminal_psi_tol_rad + tol) fail("terminal e_psi", N, plan.e_psi_rad[N]);
  if (plan.s_m[N] < p.free_space.s_min_m - tol || plan.s_m[N] > p.free_space.s_max_m + tol)
    fail("terminal s outside the free space", N, plan.s_m[N]);
  return out;
}

void keep_nearest_obstacles(LaneChangeProblem& p, double lane_width_m, int per_side) {
  const auto lane_of = [&](const SurroundingVehicleState& v) { return std::lround(v.e_y_m / lane_width_m); };
  const auto ahead = [&](const SurroundingVehicleState& v) { return v.s_m >= p.s0_m; };
  std::vector<SurroundingVehicleState> kept;
  FreeSpace fs = p.free_space;
  for (std::size_t i = 0; i < p.vehicles.size(); ++i) {
    const auto& v = p.vehicles[i];
    int nearer = 0;
    for (const auto& o : p.vehicles) {
      nearer +=
          lane_of(o) == lane_of(v) && ahead(o) == ahead(v) && std::fabs(o.s_m - p.s0_m) < std::fabs(v.s_m - p.s0_m);
    }
    const int index = static_cast<int>(i);
    if (nearer >= per_side && index != p.free_space.rear_vehicle && index != p.free_space.front_vehicle) {
      continue;
    }
    if (index == p.free_space.rear_vehicle) fs.rear_vehicle = static_cast<int>(kept.size());
    if (index == p.free_space.front_vehicle) fs.front_vehicle = static_cast<int>(kept.size());
    kept.push_back(v);
  }
  p.vehicles = std::move(kept);
  p.free_space = fs;
}

}  // namespace vil::planner
