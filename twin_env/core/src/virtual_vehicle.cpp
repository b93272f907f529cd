#include "vil/twin/virtual_vehicle.hpp"

#include <algorithm>
#include <cmath>

namespace vil::twin {

double VirtualVehicle::resistance_force_n(double v) const {
  if (v <= 0.0) {
    return 0.0;
  }
  return 0.5 * p_.air_density_kgpm3 * p_.drag_coefficient * p_.frontal_area_m2 * v * v +
         p_.rolling_resistance * p_.mass_kg * 9.81;
}

void VirtualVehicle::step(double dt, double torque_req, double angle_req, RoadHere road) {
  torque_req = std::clamp(torque_req, p_.min_wheel_torque_nm, p_.max_wheel_torque_nm);
  angle_req = std::clamp(angle_req, -p_.max_road_wheel_angle_rad, p_.max_road_wheel_angle_rad);
  s_.wheel_torque_nm += (torque_req - s_.wheel_torque_nm) * dt / p_.torque_lag_s;
  s_.road_wheel_angle_rad += (angle_req - s_.road_wheel_angle_rad) * dt / p_.steering_lag_s;
  double force = s_.wheel_torque_nm / p_.wheel_radius_m - resistance_force_n(s_.speed_mps);
  if (s_.speed_mps <= 0.0 && force < 0.0) {
    force = 0.0;  // brakes hold a standing car; they do not drive it backwards
  }
  s_.accel_mps2 = force / p_.mass_kg;
  s_.speed_mps = std::max(0.0, s_.speed_mps + s_.accel_mps2 * dt);
  s_.yaw_rate_radps = p_.steering_effectiveness * s_.speed_mps * std::tan(s_.road_wheel_angle_rad) / p_.wheelbase_m;
  s_.heading_rad += s_.yaw_rate_radps * dt;
  const double ds_m =
      s_.speed_mps * std::cos(s_.heading_rad) * dt / (1.0 - road.curvature_1pm * (s_.y_m - road.line_y_m));
  s_.x_m += ds_m;
  s_.y_m += s_.speed_mps * std::sin(s_.heading_rad) * dt;
  s_.heading_rad -= road.curvature_1pm * ds_m;
}

}  // namespace vil::twin
