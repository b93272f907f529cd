#pragma once

namespace vil::planner {

// Planner-side point-mass model parameters (paper eq. 1 and 5).
struct PointMassParams {
  double mass_kg = 1600.0;               // Ioniq PHEV curb mass ~1500 kg plus occupants
  double wheel_radius_m = 0.317;         // 225/45 R17 tyre
  double torque_motor_max_nm = 2500.0;   // T_motor: traction limit at the wheels
  double torque_brake_min_nm = -6000.0;  // T_brake: braking limit at the wheels
  // Speed gained over dt_s per newton-metre of wheel torque (eq. 1, forward Euler).
  double speed_gain_mps_per_nm(double dt_s) const { return dt_s / (mass_kg * wheel_radius_m); }
  // The model's torque for an acceleration: no road load (eq. 1), which the
  // actuator unit's feedforward adds to what it requests at the wheels.
  double torque_for_nm(double accel_mps2) const { return mass_kg * wheel_radius_m * accel_mps2; }
};

// Energy stage cost l_e = c1 T_whl v + c2 v (paper eq. 2), identified by eq. 3.
// planner.yaml's `energy` (identified by vil-energy-fit): no value here.
struct EnergyModel {
  double c1{};
  double c2{};
  double stage_power_w(double torque_nm, double speed_mps) const { return c1 * torque_nm * speed_mps + c2 * speed_mps; }
  // The clipped stage cost of eq. 4: regeneration is not credited.
  double clipped_power_w(double torque_nm, double speed_mps) const {
    const double p = stage_power_w(torque_nm, speed_mps);
    return p > 0.0 ? p : 0.0;
  }
};

}  // namespace vil::planner
