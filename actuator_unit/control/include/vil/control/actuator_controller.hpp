#pragma once

namespace vil::control {

// Actuator-level controller (paper Sec. II, ref. [adaptive_control_steering_control]):
// acceleration -> wheel torque, curvature / yaw rate -> road-wheel angle.
struct LongitudinalParams {
  double mass_kg = 1600.0, wheel_radius_m = 0.317;
  double drag_coefficient = 0.24, frontal_area_m2 = 2.2, rolling_resistance = 0.010, air_density_kgpm3 = 1.2;
  double kp_nm_per_mps2 = 300.0, ki_nm_per_mps2s = 600.0;
  double torque_min_nm = -6000.0, torque_max_nm = 2500.0;
  double torque_rate_nmps = 8000.0;
  // Drive/coast switching with hysteresis on the command's feedforward torque
  // (Rajamani, Vehicle Dynamics and Control, sec. 5.5: throttle or brake by
  // the desired acceleration against the coast-down line): from coasting or
  // braking, the drive engages only when that torque exceeds this; once
  // driving, while it stays positive. Otherwise the output is at most zero
  // (the car coasts on its road load). A hybrid starts its engine for each
  // switch to drive at speed: without the band a command at the coast-down
  // line toggles it every few periods. 0: a positive feedforward drives.
  double drive_engage_nm = 60.0;
};

struct LateralParams {
  double wheelbase_m = 2.70;
  double kp_rad_per_radps = 0.05;  // yaw-rate feedback
  double adapt_rate = 2.0;         // gradient gain of the effectiveness estimate
  double effectiveness_min = 0.5, effectiveness_max = 1.5;
  double angle_max_rad = 0.5, angle_rate_radps = 0.5;
  double adapt_min_speed_mps = 3.0;  // no adaptation at low speed (poorly excited)
};

// Feedforward from the point-mass model (m r a + r * resistance) plus PI on
// the acceleration error; the integrator stops when the output saturates
// (clamping anti-windup, also while the coast band holds it); range and rate
// limits on the torque.
class LongitudinalController {
 public:
  explicit LongitudinalController(const LongitudinalParams& p) : p_(p) {}
  double step(double dt_s, double accel_cmd_mps2, double accel_meas_mps2, double speed_mps);
  void reset(double torque_nm) {
    integral_ = 0.0;
    last_torque_nm_ = torque_nm;
  }

 private:
  LongitudinalParams p_;
  double integral_ = 0.0;
  double last_torque_nm_ = 0.0;
};

// Feedforward from the kinematic bicycle, delta = atan(L kappa) / k_hat, with
// k_hat an adaptive estimate of the steering effectiveness (yaw rate = k v
// tan(delta) / L), plus proportional yaw-rate feedback; range and rate limits.
class LateralController {
 public:
  explicit LateralController(const LateralParams& p) : p_(p) {}
  double step(double dt_s, double curvature_cmd_1pm, double yaw_rate_meas_radps, double speed_mps);
  double effectiveness_estimate() const { return k_hat_; }

 private:
  LateralParams p_;
  double k_hat_ = 1.0;
  double last_angle_rad_ = 0.0;
};

}  // namespace vil::control
