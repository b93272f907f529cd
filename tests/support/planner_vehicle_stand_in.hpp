#pragma once

// The planner's side of a closed loop around the real vil-actuator process
// (a speed controller publishing control/command over DDS, with the
// planner's heartbeat from the runtime, and a vehicle/state reader as the
// planner has) and the vehicle's side (the twin's virtual vehicle on the
// same CAN bus), for tests that need the actuator unit without SUMO.

#include <algorithm>
#include <functional>
#include <memory>
#include <vector>

#include "actuator.h"
#include "control.h"
#include "vehicle.h"
#include "vil/can/can_bus.hpp"
#include "vil/node/node_runtime.hpp"
#include "vil/twin/vehicle_can_link.hpp"

namespace vil::test {

// The runtime the stand-in runs in: process vil-planner, real time, in a run
// of the planner and the actuator unit (deploy/'s QoS profiles).
inline node::RuntimeOptions planner_runtime_options(int domain, double duration_s,
                                                    const std::string& transport = "default") {
  node::RuntimeOptions options;
  options.transport = transport;
  options.process = "vil-planner";
  options.domain_id = domain;
  options.qos_file = std::string(VIL_DEPLOY_DIR) + "/qos/vil_qos.xml";
  options.run_processes = {"vil-planner", "vil-actuator"};
  options.discovery_timeout_s = 20.0;
  options.duration_s = duration_s;
  return options;
}

class PlannerAndVehicle {
 public:
  static constexpr double kTargetSpeedMps = 4.0;

  PlannerAndVehicle(node::NodeRuntime& runtime, std::string can_uri)
      : runtime_(runtime), can_uri_(std::move(can_uri)) {}

  // Commands are sent while this returns true (seconds since the first vehicle step).
  std::function<bool(double t_s)> commanding = [](double) { return true; };

  core::Status wire() {
    auto& p = runtime_.participant();
    auto cmd = p.writer<msg::ControlCommand>(dds::topic::kControlCommand);
    auto status = p.reader<msg::ActuatorStatus>(dds::topic::kActuatorStatus);
    auto state = p.reader<msg::VehicleState>(dds::topic::kVehicleState);
    auto bus = can::open_can_bus(can_uri_);
    if (!cmd || !status || !state || !bus) {
      return core::make_error(!cmd      ? cmd.error().message
                              : !status ? status.error().message
                              : !state  ? state.error().message
                                        : bus.error().message);
    }
    command_writer_ = cmd.value();
    state.value().on_message([this](const msg::VehicleState&, const dds::SampleMeta&) { ++vehicle_states; });
    status.value().on_message([this](const msg::ActuatorStatus& s, const dds::SampleMeta& m) {
      states.push_back({m.receive_ns, s.state()});
    });
    bus_ = std::move(bus.value());
    link_.reset({});
    runtime_.add_periodic("vehicle", 100.0, [this](std::int64_t now) { step_vehicle(now); });
    runtime_.add_periodic("command", 20.0, [this](std::int64_t) { publish_command(); });
    return core::Ok{};
  }

  std::vector<std::pair<std::int64_t, msg::ActuatorState>> states;  // receive time, state
  double max_speed_mps = 0.0;
  std::vector<double> speed_after_8s_mps;  // 8 to 11 s after the start
  std::uint64_t vehicle_states = 0;
  const twin::VehicleLinkCounters& vehicle_counters() const { return link_.counters(); }

 private:
  double t_s() const { return static_cast<double>(steps_) * 0.01; }

  void step_vehicle(std::int64_t now_ns) {
    received_.clear();
    bus_->receive(received_, 64, 0);
    sent_.clear();
    link_.step(now_ns, 0.01, received_, sent_, (steps_++ % 10) == 0);
    for (const auto& f : sent_) {
      (void)bus_->send(f);
    }
    max_speed_mps = std::max(max_speed_mps, link_.truth().speed_mps);
    if (steps_ > 800 && steps_ <= 1100) {
      speed_after_8s_mps.push_back(link_.truth().speed_mps);
    }
  }

  void publish_command() {
    if (!commanding(t_s())) {
      return;
    }
    const double v = link_.truth().speed_mps;
    command_.accel_mps2(std::clamp(0.8 * (kTargetSpeedMps - v), -1.0, 1.0));
    command_.curvature_1pm(0.0);
    command_writer_->publish(command_);
  }

  node::NodeRuntime& runtime_;
  std::string can_uri_;
  std::unique_ptr<can::CanBus> bus_;
  // The vehicle's by-wire watchdog widened to 300 ms (emulation, see tests/hardware).
  twin::VehicleCanLink link_{twin::VehicleParams{}, twin::VehicleLinkParams{300'000'000, 3.0, 0.001}};
  std::vector<can::CanFrame> received_, sent_;
  std::uint64_t steps_ = 0;
  dds::Writer<msg::ControlCommand>* command_writer_ = nullptr;
  msg::ControlCommand command_;
};

}  // namespace vil::test
