#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "vil/can/frame.hpp"
#include "vil_dbc.hpp"

namespace vil::safety {

// The vehicle's CAN messages the unit receives, each with its own
// end-to-end check (common/can/vehicle.dbc).
enum class CanMessage : std::uint8_t { kWheelSpeeds, kVehicleDynamics, kSteerDriver, kPowertrainEnergy };
constexpr int kCanMessageCount = 4;
constexpr std::array<CanMessage, kCanMessageCount> kCanMessages = {
    CanMessage::kWheelSpeeds, CanMessage::kVehicleDynamics, CanMessage::kSteerDriver, CanMessage::kPowertrainEnergy};

const char* to_string(CanMessage m);
// The DBC's cycle time of the message.
std::int64_t cycle_time_ns(CanMessage m);

// What arrived of one message since the last step of the loop.
struct FrameReceipt {
  std::uint16_t good = 0;
  std::uint16_t bad_checksum = 0;  // checksum or length wrong
  std::uint16_t bad_counter = 0;   // alive counter repeated or skipped (checksum right)
  std::int64_t last_good_ns = -1;  // receive time of the newest good one
};

using FrameReceipts = std::array<FrameReceipt, kCanMessageCount>;

// The newest values of good frames.
struct VehicleFeedback {
  can::dbc::WheelSpeeds wheels;
  can::dbc::VehicleDynamics dynamics;
  can::dbc::SteerDriver steer;
  can::dbc::PowertrainEnergy energy;
  bool wheels_seen = false;
  std::int64_t dynamics_ns = -1;  // receive time of the newest good VEHICLE_DYNAMICS
};

// The vehicle's frames as the safety core reads them: decoded, checked
// (checksum, length, alive counter) and counted per message; a frame that
// fails a check changes no value.
class VehicleFrames {
 public:
  // A counter may advance by up to `max_delta_counter` (frames lost in
  // between, each already counted when it arrived corrupt); 0 or more is
  // a bad counter.
  explicit VehicleFrames(int max_delta_counter) : max_delta_counter_(max_delta_counter) {}
  // The message a frame of the vehicle's is, and whether it was good;
  // nothing for an id the unit does not read.
  struct Received {
    CanMessage message;
    bool good;
  };
  std::optional<Received> receive(const can::CanFrame& f, std::int64_t receive_ns);
  // The receipts since the last call, and a fresh start for the next step.
  FrameReceipts take_receipts();
  // Whether a good STEER_DRIVER frame since the last call reported the
  // vehicle's actuator fault.
  bool take_actuator_fault();
  const VehicleFeedback& feedback() const { return feedback_; }
  double wheel_speed_mean_mps() const;

 private:
  template <typename Message>
  bool take(const can::CanFrame& f, CanMessage m, Message& into, std::int64_t receive_ns);
  bool counter_advanced(CanMessage m, std::uint8_t counter);

  const int max_delta_counter_;
  VehicleFeedback feedback_;
  FrameReceipts receipts_{};
  bool actuator_fault_reported_ = false;
  std::array<int, kCanMessageCount> last_counter_{-1, -1, -1, -1};
};

}  // namespace vil::safety
