#include "vil/safety/vehicle_frames.hpp"

namespace vil::safety {
namespace dbc = can::dbc;
namespace {

std::size_t index(CanMessage m) {
  return static_cast<std::size_t>(m);
}

std::optional<CanMessage> message_of(std::uint32_t id) {
  switch (id) {
    case dbc::WheelSpeeds::kId: return CanMessage::kWheelSpeeds;
    case dbc::VehicleDynamics::kId: return CanMessage::kVehicleDynamics;
    case dbc::SteerDriver::kId: return CanMessage::kSteerDriver;
    case dbc::PowertrainEnergy::kId: return CanMessage::kPowertrainEnergy;
    default: return std::nullopt;
  }
}

}  // namespace

const char* to_string(CanMessage m) {
  switch (m) {
    case CanMessage::kWheelSpeeds: return "WHEEL_SPEEDS";
    case CanMessage::kVehicleDynamics: return "VEHICLE_DYNAMICS";
    case CanMessage::kSteerDriver: return "STEER_DRIVER";
    case CanMessage::kPowertrainEnergy: return "POWERTRAIN_ENERGY";
  }
  return "?";
}

std::int64_t cycle_time_ns(CanMessage m) {
  constexpr std::int64_t kMs = 1'000'000;
  switch (m) {
    case CanMessage::kWheelSpeeds: return dbc::WheelSpeeds::kCycleTimeMs * kMs;
    case CanMessage::kVehicleDynamics: return dbc::VehicleDynamics::kCycleTimeMs * kMs;
    case CanMessage::kSteerDriver: return dbc::SteerDriver::kCycleTimeMs * kMs;
    case CanMessage::kPowertrainEnergy: return dbc::PowertrainEnergy::kCycleTimeMs * kMs;
  }
  return 0;
}

bool VehicleFrames::counter_advanced(CanMessage m, std::uint8_t counter) {
  int& last = last_counter_[index(m)];
  const int delta = last < 0 ? 1 : (counter - last) & 0x0F;
  last = counter;
  return delta >= 1 && delta <= max_delta_counter_;
}

template <typename Message>
bool VehicleFrames::take(const can::CanFrame& f, CanMessage m, Message& into, std::int64_t receive_ns) {
  auto& receipt = receipts_[index(m)];
  Message decoded;
  std::uint8_t counter = 0;
  if (!dbc::decode(f, decoded, counter).ok()) {
    ++receipt.bad_checksum;
    return false;
  }
  if (!counter_advanced(m, counter)) {
    ++receipt.bad_counter;
    return false;
  }
  into = decoded;
  ++receipt.good;
  receipt.last_good_ns = receive_ns;
  return true;
}

std::optional<VehicleFrames::Received> VehicleFrames::receive(const can::CanFrame& f, std::int64_t receive_ns) {
  const auto m = message_of(f.id);
  if (!m) return std::nullopt;
  bool good = false;
  switch (*m) {
    case CanMessage::kWheelSpeeds:
      good = take(f, *m, feedback_.wheels, receive_ns);
      feedback_.wheels_seen = feedback_.wheels_seen || good;
      break;
    case CanMessage::kVehicleDynamics:
      good = take(f, *m, feedback_.dynamics, receive_ns);
      if (good) feedback_.dynamics_ns = receive_ns;
      break;
    case CanMessage::kSteerDriver:
      good = take(f, *m, feedback_.steer, receive_ns);
      actuator_fault_reported_ = actuator_fault_reported_ || (good && feedback_.steer.actuator_fault);
      break;
    case CanMessage::kPowertrainEnergy: good = take(f, *m, feedback_.energy, receive_ns); break;
  }
  return Received{*m, good};
}

FrameReceipts VehicleFrames::take_receipts() {
  FrameReceipts out = receipts_;
  receipts_ = FrameReceipts{};
  return out;
}

bool VehicleFrames::take_actuator_fault() {
  const bool reported = actuator_fault_reported_;
  actuator_fault_reported_ = false;
  return reported;
}

double VehicleFrames::wheel_speed_mean_mps() const {
  const auto& w = feedback_.wheels;
  return 0.25 * (w.wheel_speed_fl_mps + w.wheel_speed_fr_mps + w.wheel_speed_rl_mps + w.wheel_speed_rr_mps);
}

}  // namespace vil::safety
