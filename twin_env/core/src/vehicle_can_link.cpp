#include "vil/twin/vehicle_can_link.hpp"

#include <algorithm>
#include <cmath>

#include "vil_dbc.hpp"

namespace vil::twin {

void VehicleCanLink::step(std::int64_t now_ns, double dt_s, const std::vector<can::CanFrame>& received,
                          std::vector<can::CanFrame>& out, bool send_energy) {
  for (const auto& f : received) {
    can::dbc::ActCmd cmd;
    std::uint8_t counter = 0;
    if (f.id != can::dbc::ActCmd::kId) continue;
    if (!can::dbc::decode(f, cmd, counter).ok() || command_counter_.check(counter) != can::CodecError::kOk) {
      ++counters_.commands_rejected;
      continue;
    }
    ++counters_.commands_accepted;
    released_ = !cmd.enable;
    if (cmd.enable) {
      torque_request_nm_ = cmd.wheel_torque_req_nm;
      angle_request_rad_ = cmd.steer_angle_req_rad;
      last_valid_ns_ = now_ns;
    }
  }
  const bool timed_out = last_valid_ns_ >= 0 && now_ns - last_valid_ns_ > link_.watchdog_ns;
  const bool watchdog = timed_out && !released_;
  // No command to obey: never engaged, released, or the watchdog's.
  const bool starved = last_valid_ns_ < 0 || released_ || timed_out;
  if (watchdog && !watchdog_active_) {
    ++counters_.watchdog_activations;
  }
  watchdog_active_ = watchdog;
  double torque = torque_request_nm_;
  if (!starved) {
    watchdog_accel_mps2_ = car_.state().accel_mps2;
  }
  if (starved) {
    // By-wire watchdog or released after an engagement: a jerk-limited stop from the acceleration it
    // found; never engaged: hold.
    const auto& p = car_.params();
    const auto& s = car_.state();
    watchdog_accel_mps2_ = std::max(-link_.watchdog_decel_mps2, watchdog_accel_mps2_ - link_.watchdog_jerk_mps3 * dt_s);
    const double accel_mps2 = last_valid_ns_ >= 0 ? watchdog_accel_mps2_ : -link_.watchdog_decel_mps2;
    const double force_n = p.mass_kg * accel_mps2 + car_.resistance_force_n(s.speed_mps);
    torque = s.speed_mps > 0.0 ? force_n * p.wheel_radius_m : -500.0;
  }
  const int substeps = std::max(1, static_cast<int>(std::lround(dt_s / link_.substep_s)));
  for (int i = 0; i < substeps; ++i) {
    const RoadHere road{road_ != nullptr ? road_->curvature_1pm(car_.state().x_m) : 0.0, road_line_y_m_};
    car_.step(dt_s / substeps, torque, starved ? 0.0 : angle_request_rad_, road);
  }
  const auto& s = car_.state();
  // One alive counter per frame: each advances by one per frame of its own id.
  const auto counter = static_cast<std::uint8_t>(tx_counter_++ & 0x0F);
  can::CanFrame f;
  if (can::dbc::encode(can::dbc::WheelSpeeds{s.speed_mps, s.speed_mps, s.speed_mps, s.speed_mps}, counter, f).ok())
    out.push_back(f);
  if (can::dbc::encode(can::dbc::VehicleDynamics{s.speed_mps, s.yaw_rate_radps, std::clamp(s.accel_mps2, -20.0, 20.0)},
                       counter, f)
          .ok())
    out.push_back(f);
  if (can::dbc::encode(can::dbc::SteerDriver{s.road_wheel_angle_rad, 0.0, false, watchdog_active_, 0.0}, counter, f)
          .ok())
    out.push_back(f);
  const auto power = powertrain_.step(dt_s, s.wheel_torque_nm, s.speed_mps);
  fuel_j_ += power.fuel_power_w * dt_s;
  battery_j_ += power.battery_power_w * dt_s;
  energy_window_s_ += dt_s;
  if (send_energy) {
    const double voltage = power.battery_voltage_v;
    const double fuel_gps = fuel_j_ / energy_window_s_ / kGasolineLowerHeatingValueJPerG;
    const double current_a = std::clamp(battery_j_ / energy_window_s_ / voltage, -327.0, 327.0);
    const auto energy_counter = static_cast<std::uint8_t>(energy_tx_counter_++ & 0x0F);
    if (can::dbc::encode(can::dbc::PowertrainEnergy{std::min(fuel_gps, 65.5), voltage, current_a}, energy_counter, f)
            .ok())
      out.push_back(f);
    fuel_j_ = battery_j_ = energy_window_s_ = 0.0;
  }
}

}  // namespace vil::twin
