#include "vil/twin/phev_powertrain.hpp"

#include <algorithm>
#include <cmath>

namespace vil::twin {

namespace {

constexpr double kFourPi = 4.0 * 3.14159265358979323846;

// Battery current for a terminal power P = (Voc - R I) I, the physical root.
double battery_current_for(const PowertrainParams& p, double terminal_power_w) {
  const double voc = p.battery_open_circuit_v;
  const double disc = std::max(0.0, voc * voc - 4.0 * p.battery_resistance_ohm * terminal_power_w);
  return (voc - std::sqrt(disc)) / (2.0 * p.battery_resistance_ohm);
}

double engine_fuel_power_w(const PowertrainParams& p, double brake_power_w, double speed_mps) {
  // Under load the transmission keeps the engine at or above its lowest driving speed (lower gears).
  const double omega = std::max(p.engine_min_driving_radps, p.engine_radps_per_mps * speed_mps);
  const double loss_w = p.engine_loss_mep_pa * p.engine_displacement_m3 * omega / kFourPi;
  return (brake_power_w + loss_w) / p.engine_marginal_efficiency;
}

}  // namespace

PowertrainOutput powertrain_power(const PowertrainParams& p, double wheel_torque_nm, double speed_mps) {
  const double v = std::max(0.0, speed_mps);
  const double wheel_power_w = wheel_torque_nm / p.wheel_radius_m * v;
  PowertrainOutput out;
  double electric_w = p.auxiliary_power_w;  // drawn from the battery terminals
  if (wheel_power_w > 0.0) {
    const double shaft_w = wheel_power_w / p.transmission_efficiency;
    const bool electric =
        v < p.electric_launch_below_mps && shaft_w <= p.motor_max_power_w && shaft_w <= p.engine_on_above_demand_w;
    if (electric) {
      electric_w += shaft_w / p.motor_efficiency;
    } else {
      const double assist_w = std::clamp(shaft_w - p.motor_assist_above_w, 0.0, p.motor_max_power_w);
      const double engine_w = std::min(shaft_w - assist_w, p.engine_max_power_w);
      out.engine_on = true;
      out.fuel_power_w = engine_fuel_power_w(p, engine_w, v);
      electric_w += (shaft_w - engine_w) / p.motor_efficiency;  // motor assist beyond the engine
    }
  } else if (wheel_power_w < 0.0 && v >= p.regen_min_speed_mps) {
    const double regen_shaft_w = std::min(-wheel_power_w * p.regen_share, p.motor_max_power_w);
    electric_w -= regen_shaft_w * p.transmission_efficiency * p.motor_efficiency;
  }
  out.battery_current_a = battery_current_for(p, electric_w);
  out.battery_voltage_v = p.battery_open_circuit_v - p.battery_resistance_ohm * out.battery_current_a;
  out.battery_power_w = out.battery_voltage_v * out.battery_current_a;
  return out;
}

PowertrainOutput PhevPowertrain::step(double dt_s, double wheel_torque_nm, double speed_mps) {
  PowertrainOutput out = powertrain_power(p_, wheel_torque_nm, speed_mps);
  if (out.engine_on && !engine_on_ && dt_s > 0.0) {
    out.fuel_power_w += p_.engine_restart_fuel_g * kGasolineLowerHeatingValueJPerG / dt_s;
  }
  engine_on_ = out.engine_on;
  return out;
}

double mpge(double distance_m, double energy_j) {
  if (energy_j <= 0.0) {
    return 0.0;
  }
  return (distance_m / kMetresPerMile) / (energy_j / kJoulesPerUsGallonEquivalent);
}

}  // namespace vil::twin
