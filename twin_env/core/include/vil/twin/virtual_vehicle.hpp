#pragma once

namespace vil::twin {

// The virtual stand-in for the paper's Hyundai Ioniq Plug-In Hybrid:
// longitudinal dynamics with rolling resistance, aerodynamic drag and a
// first-order torque actuator lag, and a kinematic bicycle with a lagged
// road-wheel steering angle. Integrated with forward Euler at 1 ms or finer.
struct VehicleParams {
  double mass_kg = 1600.0;         // Ioniq PHEV curb mass 1495-1550 kg (Hyundai spec sheet) + occupants
  double wheel_radius_m = 0.317;   // 225/45 R17 tyre
  double drag_coefficient = 0.24;  // Ioniq Cd 0.24 (Hyundai press release, 2016)
  double frontal_area_m2 = 2.2;    // estimate for a 1.82 m wide, 1.45 m tall hatchback
  double rolling_resistance = 0.010;
  double air_density_kgpm3 = 1.2;
  double wheelbase_m = 2.70;  // Ioniq wheelbase 2700 mm (Hyundai spec sheet)
  double torque_lag_s = 0.15;
  double steering_lag_s = 0.10;
  double max_wheel_torque_nm = 2500.0;
  double min_wheel_torque_nm = -6000.0;
  double max_road_wheel_angle_rad = 0.6;
  double steering_effectiveness = 1.0;  // < 1: understeer-like loss the actuator unit must adapt to
};

struct VehicleTruth {
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
  double speed_mps = 0.0, accel_mps2 = 0.0, yaw_rate_radps = 0.0;
  double wheel_torque_nm = 0.0;       // actual, after the actuator lag
  double road_wheel_angle_rad = 0.0;  // actual
};

// The road the car drives along when its x and y are a route frame's (x the
// station along a reference line, y the lateral position): the line's
// curvature at the car's station and the y of the line itself. On a curve
// the station advances by v cos(psi) / (1 - kappa (y - y_line)) and the
// heading relative to the road turns by -kappa ds; on a straight road (the
// default) the frame is the plane and the step is plain Cartesian.
struct RoadHere {
  double curvature_1pm = 0.0;
  double line_y_m = 0.0;
};

class VirtualVehicle {
 public:
  explicit VirtualVehicle(const VehicleParams& p) : p_(p) {}
  void reset(const VehicleTruth& state) { s_ = state; }
  void step(double dt_s, double torque_request_nm, double road_wheel_angle_request_rad, RoadHere road = {});
  const VehicleTruth& state() const { return s_; }
  const VehicleParams& params() const { return p_; }
  double resistance_force_n(double speed_mps) const;

 private:
  VehicleParams p_;
  VehicleTruth s_;
};

}  // namespace vil::twin
