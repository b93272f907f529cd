#include "vil/control/actuator_controller.hpp"

#include <algorithm>
#include <cmath>

namespace vil::control {

double LongitudinalController::step(double dt, double a_cmd, double a_meas, double v) {
  const double resistance = v > 0.0 ? 0.5 * p_.air_density_kgpm3 * p_.drag_coefficient * p_.frontal_area_m2 * v * v +
                                          p_.rolling_resistance * p_.mass_kg * 9.81
                                    : 0.0;
  const double feedforward = p_.wheel_radius_m * (p_.mass_kg * a_cmd + resistance);
  const double error = a_cmd - a_meas;
  const double unclamped = feedforward + p_.kp_nm_per_mps2 * error + p_.ki_nm_per_mps2s * (integral_ + error * dt);
  const double lo = std::max(p_.torque_min_nm, last_torque_nm_ - p_.torque_rate_nmps * dt);
  const double hi = std::min(p_.torque_max_nm, last_torque_nm_ + p_.torque_rate_nmps * dt);
  double torque = std::clamp(unclamped, lo, hi);
  // Drive only where the command itself asks for it (its feedforward above the
  // coast-down line, by the band from coasting or braking): the feedback does
  // not toggle the drive on the way into a slow-down.
  const bool drive_demanded = feedforward > (last_torque_nm_ > 0.0 ? 0.0 : p_.drive_engage_nm);
  if (!drive_demanded && torque > 0.0) {
    torque = 0.0;
  }
  if (torque == unclamped) {
    integral_ += error * dt;  // integrate only while the output is not limited
  }
  last_torque_nm_ = torque;
  return torque;
}

double LateralController::step(double dt, double kappa_cmd, double r_meas, double v) {
  const double r_cmd = v * kappa_cmd;
  const double geometric = std::atan(p_.wheelbase_m * kappa_cmd);
  // Gradient step on the yaw-rate prediction error of the effectiveness model.
  if (v > p_.adapt_min_speed_mps && std::fabs(last_angle_rad_) > 1e-4) {
    const double regressor = v * std::tan(last_angle_rad_) / p_.wheelbase_m;
    const double predicted = k_hat_ * regressor;
    k_hat_ += p_.adapt_rate * (r_meas - predicted) * regressor / (1e-3 + regressor * regressor) * dt;
    k_hat_ = std::clamp(k_hat_, p_.effectiveness_min, p_.effectiveness_max);
  }
  const double wanted = geometric / k_hat_ + p_.kp_rad_per_radps * (r_cmd - r_meas);
  const double lo = std::max(-p_.angle_max_rad, last_angle_rad_ - p_.angle_rate_radps * dt);
  const double hi = std::min(p_.angle_max_rad, last_angle_rad_ + p_.angle_rate_radps * dt);
  last_angle_rad_ = std::clamp(wanted, lo, hi);
  return last_angle_rad_;
}

}  // namespace vil::control
