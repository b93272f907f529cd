#pragma once

#include <Eigen/Dense>
#include <vector>

namespace vil::planner {

// Tracking MPC (the paper's vehicle controller, ref. [kim2023trajectory]):
// tracks the 50-point plan at the control rate and outputs an acceleration
// and a curvature (and the yaw rate v * kappa).
//
// Formulation: two linear time-varying error models along the plan,
// longitudinal [s - s_ref, v - v_ref] with input a - a_ref and lateral
// [e_y, e_psi] (linearised at the planned speed) with input kappa - kappa_ref;
// each is a condensed QP over H steps with box bounds on the input, solved by
// accelerated projected gradient (FISTA) on Eigen. The problems are tiny
// (H <= 40 inputs), have only box constraints and must run in well under a
// millisecond with no allocation: a dense condensed QP with a first-order
// box solver fits that exactly, where Ipopt would allocate and take longer.
//
// The lateral weights keep the loop's bandwidth below what the steering
// chain (actuator lag, 0.5 rad/s road-wheel rate limit, 100 Hz actuator
// loop) follows: a 1 s horizon with a light curvature penalty corrects a 1 m
// offset at 12 m/s with 0.06 1/m and weaves with growing amplitude
// (test_lateral_closed_loop).
struct TrackingMpcParams {
  int horizon = 40;
  double dt_s = 0.05;
  double q_s = 1.0, q_v = 2.0, r_a = 0.5, r_da = 2.0;
  double q_ey = 2.0, q_epsi = 4.0, r_kappa = 2000.0, r_dkappa = 1000.0;
  double accel_min_mps2{}, accel_max_mps2{};  // planner.yaml's `mpc`
  double curvature_abs_max_1pm = 0.1;
  int iterations = 60;
};

struct TrackingReference {  // sampled at the MPC's dt, `horizon` + 1 points from now
  std::vector<double> s_m, v_mps, a_mps2, kappa_1pm;
};

struct TrackingState {
  double s_m = 0.0, v_mps = 0.0, e_y_m = 0.0, e_psi_rad = 0.0;
};

struct TrackingCommand {
  double accel_mps2 = 0.0;
  double curvature_1pm = 0.0;
  double yaw_rate_radps = 0.0;
};

class TrackingMpc {
 public:
  explicit TrackingMpc(const TrackingMpcParams& params);
  // No allocation: every matrix is sized in the constructor.
  TrackingCommand step(const TrackingState& state, const TrackingReference& ref);
  const TrackingMpcParams& params() const { return params_; }

 private:
  struct Channel {
    Eigen::MatrixXd hessian;   // H x H
    Eigen::VectorXd gradient;  // H
    Eigen::VectorXd lower, upper, u, y, u_prev;
    Eigen::MatrixXd gamma;  // (2H) x H state response to inputs
    Eigen::VectorXd free;   // (2H) free response
  };
  void condense(Channel& c, const double* a12, const double* b2, const Eigen::Vector2d& x0, double q1, double q2,
                double r, double rd, double u_before);
  void solve_box_qp(Channel& c);

  TrackingMpcParams params_;
  Channel lon_, lat_;
  std::vector<double> a12_, b2_;
  double last_accel_offset_ = 0.0;
  double last_kappa_offset_ = 0.0;
};

}  // namespace vil::planner
