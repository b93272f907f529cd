#pragma once

#include <cstdint>
#include <vector>

#include "vil/can/frame.hpp"
#include "vil/can/signal_codec.hpp"
#include "vil/twin/phev_powertrain.hpp"
#include "vil/twin/reference_line.hpp"
#include "vil/twin/virtual_vehicle.hpp"

namespace vil::twin {

// The virtual vehicle's side of the CAN interface (vehicle.dbc): obeys
// ACT_CMD frames, sends the sensor frames, and has its own by-wire watchdog:
// no valid, enabled command for `watchdog_ns` -> it brakes to a stop with
// bounded jerk, and reports the by-wire fault on STEER_DRIVER's
// ActuatorFault until commands return. Valid commands without `enable` are
// the actuator unit releasing the car (no authority: before it engages, or
// after a reset): the driverless vehicle holds itself on the brake, with the
// same jerk bound, and reports no fault.
struct VehicleLinkParams {
  std::int64_t watchdog_ns = 100'000'000;
  double watchdog_decel_mps2 = 3.0;
  double watchdog_jerk_mps3 = 5.0;
  double substep_s = 0.001;
};

struct VehicleLinkCounters {
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t watchdog_activations = 0;
};

class VehicleCanLink {
 public:
  VehicleCanLink(const VehicleParams& vehicle, const VehicleLinkParams& link,
                 const PowertrainParams& powertrain = PowertrainParams{})
      : car_(vehicle), link_(link), powertrain_(powertrain) {}
  void reset(const VehicleTruth& start) { car_.reset(start); }
  // The route frame the truth is kept in (x station, y lateral), and the y
  // of its reference line; without one the road is straight.
  void set_road(const ReferenceLine* line, double line_y_m) {
    road_ = line;
    road_line_y_m_ = line_y_m;
  }
  // One period: frames received, then the vehicle integrated for dt, then the
  // sensor frames to send (appended to `out`, one set per call).
  void step(std::int64_t now_ns, double dt_s, const std::vector<can::CanFrame>& received,
            std::vector<can::CanFrame>& out, bool send_energy);
  const VehicleTruth& truth() const { return car_.state(); }
  const VehicleLinkCounters& counters() const { return counters_; }
  bool watchdog_braking() const { return watchdog_active_; }

 private:
  VirtualVehicle car_;
  const ReferenceLine* road_ = nullptr;
  double road_line_y_m_ = 0.0;
  VehicleLinkParams link_;
  VehicleLinkCounters counters_;
  can::AliveCounterCheck command_counter_;
  double torque_request_nm_ = 0.0;
  double angle_request_rad_ = 0.0;
  std::int64_t last_valid_ns_ = -1;
  bool released_ = false;  // the last valid command had no `enable`
  bool watchdog_active_ = false;
  double watchdog_accel_mps2_ = 0.0;    // the watchdog's deceleration ramp
  std::uint8_t tx_counter_ = 0;         // shared by the three 100 Hz frames, sent together
  std::uint8_t energy_tx_counter_ = 0;  // the 10 Hz energy frame
  PhevPowertrain powertrain_;
  // Energy since the last energy frame, sent as the mean power over it so that nothing is lost between frames.
  double fuel_j_ = 0.0, battery_j_ = 0.0, energy_window_s_ = 0.0;
};

}  // namespace vil::twin
