#include "vil/planner/tracking_mpc.hpp"

#include <algorithm>
#include <cmath>

namespace vil::planner {

namespace {
void size_channel(Eigen::Index h, Eigen::MatrixXd& hess, Eigen::VectorXd& grad, Eigen::VectorXd& lo,
                  Eigen::VectorXd& hi, Eigen::VectorXd& u, Eigen::VectorXd& y, Eigen::VectorXd& up,
                  Eigen::MatrixXd& gamma, Eigen::VectorXd& free) {
  hess.setZero(h, h);
  grad.setZero(h);
  lo.setZero(h);
  hi.setZero(h);
  u.setZero(h);
  y.setZero(h);
  up.setZero(h);
  gamma.setZero(2 * h, h);
  free.setZero(2 * h);
}
}  // namespace

TrackingMpc::TrackingMpc(const TrackingMpcParams& params) : params_(params) {
  const Eigen::Index h = params.horizon;
  for (Channel* c : {&lon_, &lat_}) {
    size_channel(h, c->hessian, c->gradient, c->lower, c->upper, c->u, c->y, c->u_prev, c->gamma, c->free);
  }
  a12_.assign(static_cast<std::size_t>(h), 0.0);
  b2_.assign(static_cast<std::size_t>(h), 0.0);
}

// Model x_{k+1} = [1 a12_k; 0 1] x_k + [0; b2_k] u_k. Cost sum_k q1 x1^2 + q2 x2^2
// over x_1..x_H, plus r u^2 and rd (u_k - u_{k-1})^2 (u_{-1} = u_before).
void TrackingMpc::condense(Channel& c, const double* a12, const double* b2, const Eigen::Vector2d& x0, double q1,
                           double q2, double r, double rd, double u_before) {
  const int h = params_.horizon;
  Eigen::Vector2d x = x0;
  c.gamma.setZero();
  for (int k = 0; k < h; ++k) {
    // Free response.
    x = Eigen::Vector2d(x(0) + a12[k] * x(1), x(1));
    c.free.segment<2>(2 * k) = x;
    // Response to u_j, j <= k: propagate the previous column block one step.
    for (int j = 0; j <= k; ++j) {
      Eigen::Vector2d g = k == j ? Eigen::Vector2d(0.0, b2[k])
                                 : Eigen::Vector2d(c.gamma(2 * (k - 1), j) + a12[k] * c.gamma(2 * (k - 1) + 1, j),
                                                   c.gamma(2 * (k - 1) + 1, j));
      c.gamma(2 * k, j) = g(0);
      c.gamma(2 * k + 1, j) = g(1);
    }
  }
  // H = Gamma^T Q Gamma + R + Rd D^T D;  g = Gamma^T Q free - rd u_before e_0.
  c.hessian.setZero();
  c.gradient.setZero();
  for (int k = 0; k < h; ++k) {
    for (int i = 0; i < h; ++i) {
      const double gi0 = c.gamma(2 * k, i), gi1 = c.gamma(2 * k + 1, i);
      c.gradient(i) += q1 * gi0 * c.free(2 * k) + q2 * gi1 * c.free(2 * k + 1);
      for (int j = 0; j <= i; ++j) {
        c.hessian(i, j) += q1 * gi0 * c.gamma(2 * k, j) + q2 * gi1 * c.gamma(2 * k + 1, j);
      }
    }
  }
  for (int i = 0; i < h; ++i) {
    c.hessian(i, i) += r + rd * (i + 1 < h ? 2.0 : 1.0);
    if (i > 0) {
      c.hessian(i, i - 1) -= rd;
    }
  }
  c.gradient(0) -= rd * u_before;
  c.hessian.triangularView<Eigen::StrictlyUpper>() = c.hessian.transpose();
}

void TrackingMpc::solve_box_qp(Channel& c) {
  // Lipschitz constant of the gradient: Gershgorin bound on the largest eigenvalue.
  double lipschitz = 0.0;
  for (Eigen::Index i = 0; i < c.hessian.rows(); ++i) {
    lipschitz = std::max(lipschitz, c.hessian.row(i).cwiseAbs().sum());
  }
  const double step = 1.0 / lipschitz;
  c.u = c.u.cwiseMax(c.lower).cwiseMin(c.upper);
  c.y = c.u;
  double t = 1.0;
  for (int it = 0; it < params_.iterations; ++it) {
    c.u_prev = c.u;
    c.u.noalias() = c.y - step * (c.hessian * c.y + c.gradient);
    c.u = c.u.cwiseMax(c.lower).cwiseMin(c.upper);
    const double t_next = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * t * t));
    c.y = c.u + ((t - 1.0) / t_next) * (c.u - c.u_prev);
    t = t_next;
  }
}

TrackingCommand TrackingMpc::step(const TrackingState& state, const TrackingReference& ref) {
  const int h = params_.horizon;
  const double dt = params_.dt_s;
  const auto at = [](const std::vector<double>& a, int i) {
    return a.empty() ? 0.0 : a[static_cast<std::size_t>(std::min<int>(i, static_cast<int>(a.size()) - 1))];
  };
  // Longitudinal: a12 = dt, b2 = dt.
  for (int k = 0; k < h; ++k) {
    a12_[static_cast<std::size_t>(k)] = dt;
    b2_[static_cast<std::size_t>(k)] = dt;
  }
  const Eigen::Vector2d lon0(state.s_m - at(ref.s_m, 0), state.v_mps - at(ref.v_mps, 0));
  condense(lon_, a12_.data(), b2_.data(), lon0, params_.q_s, params_.q_v, params_.r_a, params_.r_da,
           last_accel_offset_);
  for (int k = 0; k < h; ++k) {
    lon_.lower(k) = params_.accel_min_mps2 - at(ref.a_mps2, k);
    lon_.upper(k) = params_.accel_max_mps2 - at(ref.a_mps2, k);
  }
  solve_box_qp(lon_);
  // Lateral: a12 = dt v_k, b2 = dt v_k (heading error rate v (kappa - kappa_ref)).
  for (int k = 0; k < h; ++k) {
    const double v = std::max(at(ref.v_mps, k), 0.5);
    a12_[static_cast<std::size_t>(k)] = dt * v;
    b2_[static_cast<std::size_t>(k)] = dt * v;
  }
  const Eigen::Vector2d lat0(state.e_y_m, state.e_psi_rad);
  condense(lat_, a12_.data(), b2_.data(), lat0, params_.q_ey, params_.q_epsi, params_.r_kappa, params_.r_dkappa,
           last_kappa_offset_);
  for (int k = 0; k < h; ++k) {
    lat_.lower(k) = -params_.curvature_abs_max_1pm - at(ref.kappa_1pm, k);
    lat_.upper(k) = params_.curvature_abs_max_1pm - at(ref.kappa_1pm, k);
  }
  solve_box_qp(lat_);
  last_accel_offset_ = lon_.u(0);
  last_kappa_offset_ = lat_.u(0);
  TrackingCommand cmd;
  cmd.accel_mps2 = at(ref.a_mps2, 0) + lon_.u(0);
  cmd.curvature_1pm = at(ref.kappa_1pm, 0) + lat_.u(0);
  cmd.yaw_rate_radps = state.v_mps * cmd.curvature_1pm;
  return cmd;
}

}  // namespace vil::planner
