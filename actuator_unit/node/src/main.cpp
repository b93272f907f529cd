// vil-actuator: the MicroAutoBox II (paper Sec. V-A): actuator controller and
// fail-safe logic, and the only process that talks CAN to the vehicle.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "actuator.h"
#include "actuator_config.hpp"
#include "control.h"
#include "health.h"
#include "operator.h"
#include "plan.h"
#include "vehicle.h"
#include "vil/control/actuator_controller.hpp"
#include "vil/core/late_input_retry.hpp"
#include "vil/log/log.hpp"
#include "vil/metrics/latency_histogram.hpp"
#include "vil/node/can_channel.hpp"
#include "vil/node/node_cli.hpp"
#include "vil/safety/fail_safe.hpp"
#include "vil_dbc.hpp"

namespace {

using vil::actuator_node::ActuatorConfig;
using vil::actuator_node::read_actuator_config;
using vil::node::NodeRuntime;
namespace dbc = vil::can::dbc;
namespace safety = vil::safety;

vil::msg::ActuatorState to_msg(safety::SafetyState s) {
  switch (s) {
    case safety::SafetyState::kInit: return vil::msg::ACTUATOR_INIT;
    case safety::SafetyState::kReady: return vil::msg::ACTUATOR_READY;
    case safety::SafetyState::kEngaged: return vil::msg::ACTUATOR_ENGAGED;
    case safety::SafetyState::kDegraded: return vil::msg::ACTUATOR_DEGRADED;
    case safety::SafetyState::kFailsafe: return vil::msg::ACTUATOR_FAILSAFE;
    case safety::SafetyState::kManual: return vil::msg::ACTUATOR_MANUAL;
  }
  return vil::msg::ACTUATOR_INIT;
}

vil::msg::EndToEndState to_msg(safety::E2eState s) {
  switch (s) {
    case safety::E2eState::kNoData: return vil::msg::E2E_NODATA;
    case safety::E2eState::kInit: return vil::msg::E2E_INIT;
    case safety::E2eState::kValid: return vil::msg::E2E_VALID;
    case safety::E2eState::kInvalid: return vil::msg::E2E_INVALID;
  }
  return vil::msg::E2E_INVALID;
}

constexpr double kLateFrameRetryStep_s = 0.0005;
// Frames often late (0 to about 2 ms after the period's start): the unit's
// periods move this much later, so that the frames come in before they start.
constexpr double kLateFramePhaseShift_s = 0.003;

class ActuatorNode {
 public:
  ActuatorNode(NodeRuntime& runtime, const ActuatorConfig& config)
      : runtime_(runtime),
        config_(config),
        fail_safe_(config.limits, config.auto_engage ? safety::AutoEngage::kFirstOnly : safety::AutoEngage::kNever),
        stop_(config.stop),
        steer_(config.lane_hold),
        longitudinal_(config.longitudinal),
        lateral_(vil::control::LateralParams{}),
        frames_(config.limits.can_max_delta_counter) {}
  ~ActuatorNode() {
    if (state_publication_.retried() + state_publication_.stale() > 0) {
      spdlog::info(
          "vehicle/state: {} periods on time, {} waited for a late dynamics frame, {} went without it; the "
          "periods moved {} times by {} ms",
          state_publication_.on_time(), state_publication_.retried(), state_publication_.stale(), phase_shifts_,
          kLateFramePhaseShift_s * 1e3);
    }
  }

  vil::core::Status wire() {
    auto& p = runtime_.participant();
    auto command = p.reader<vil::msg::ControlCommand>(vil::dds::topic::kControlCommand);
    auto traj = p.reader<vil::msg::Trajectory>(vil::dds::topic::kTrajectory);
    auto status = p.writer<vil::msg::ActuatorStatus>(vil::dds::topic::kActuatorStatus);
    if (!command || !traj || !status) {
      return vil::core::make_error(!command ? command.error().message
                                   : !traj  ? traj.error().message
                                            : status.error().message);
    }
    command.value().on_message([this](const vil::msg::ControlCommand& m, const vil::dds::SampleMeta& meta) {
      pending_command_ =
          safety::CommandSample{m.accel_mps2(),
                                m.curvature_1pm(),
                                m.header().source_stamp_ns(),
                                meta.receive_ns,
                                {m.stop_lane_offset_m(), m.stop_lane_heading_rad(), m.road_curvature_1pm()},
                                m.header().sequence_number(),
                                m.header().source() == command_writer_};
      pending_vehicle_sensor_ns_ = m.vehicle_sensor_ns();
      // How long after its sensor frame a command arrives: what actuation_offset_s must cover.
      if (m.vehicle_sensor_ns() >= 0) sensor_to_command_.record(meta.receive_ns - m.vehicle_sensor_ns());
    });
    auto request = p.reader<vil::msg::OperatorRequest>(vil::dds::topic::kOperatorRequest);
    if (!request) return request.error();
    request.value().on_message([this](const vil::msg::OperatorRequest& r, const vil::dds::SampleMeta&) {
      const bool reset = r.action() == vil::msg::OPERATOR_RESET;
      (reset ? reset_pending_ : engage_pending_) = true;
      spdlog::info("operator '{}' requests {}", r.operator_name(), reset ? "reset" : "engage");
    });
    runtime_.on_heartbeat([this](const vil::msg::Heartbeat& hb, std::int64_t receive_ns) {
      if (hb.process() == vil::dds::process::kPlanner) last_heartbeat_ns_ = receive_ns;
    });
    status_writer_ = status.value();
    if (config_.can_bus != "none") {
      const auto uri = vil::node::resolve_can_uri(config_.can_bus, runtime_.options().domain_id, false);
      auto bus = vil::can::open_can_bus(uri);
      if (!bus) return bus.error();
      channel_ = std::make_unique<vil::node::CanChannel>("vehicle", std::move(bus.value()));
      runtime_.add_lockstep_link(channel_.get());
      auto state = p.writer<vil::msg::VehicleState>(vil::dds::topic::kVehicleState);
      auto energy = p.writer<vil::msg::EnergyMeasurement>(vil::dds::topic::kEnergyMeasurement);
      if (!state || !energy) return vil::core::make_error(!state ? state.error().message : energy.error().message);
      state_writer_ = state.value();
      energy_writer_ = energy.value();
      spdlog::info("vehicle CAN bus {}", uri);
    }
    status_.state(vil::msg::ACTUATOR_INIT);
    status_.reason("start");
    status_.e2e_checks().resize(kE2eChecks);
    for (const auto m : safety::kCanMessages) {
      const auto i = static_cast<std::size_t>(m);
      status_.e2e_checks()[i].message(safety::to_string(m));
      runtime_.add_counter(std::string("e2e_errors_") + safety::to_string(m), &e2e_errors_[i]);
    }
    status_.e2e_checks()[kCommandCheck].message(std::string(vil::dds::topic::kControlCommand));
    runtime_.add_counter("e2e_errors_control_command", &e2e_errors_[kCommandCheck]);
    runtime_.add_histogram("sensor_to_actuation", &sensor_to_actuation_);
    runtime_.add_counter("failsafe_entries", &failsafe_entries_);
    runtime_.add_histogram("sensor_to_command", &sensor_to_command_);
    runtime_.add_periodic("sensor", config_.loop_rate_hz, [this](std::int64_t now) { sense(now); });
    // Lockstep releases a tick's frames with the tick: there is nothing to wait for.
    if (runtime_.options().mode == vil::node::TimeMode::kRealtime && config_.late_frame_retry_s > 0.0) {
      state_publication_ = vil::core::LateInputRetry(true);
      const int retries = static_cast<int>(std::ceil(config_.late_frame_retry_s / kLateFrameRetryStep_s - 1e-9));
      for (int k = 1; k <= retries; ++k) {
        const double after_s = std::min(k * kLateFrameRetryStep_s, config_.late_frame_retry_s);
        runtime_.add_periodic(
            "sensor_retry_" + std::to_string(k), config_.loop_rate_hz,
            [this, last = k == retries](std::int64_t now) { sense_late(now, last); }, vil::core::s_to_ns(after_s));
      }
    }
    runtime_.add_periodic(
        "actuator", config_.loop_rate_hz, [this](std::int64_t now) { step(now); },
        vil::core::s_to_ns(config_.actuation_offset_s));
    return vil::core::Ok{};
  }

 private:
  // The period's first half: the vehicle's frames in, vehicle/state out.
  void sense(std::int64_t now_ns) {
    const bool fresh = read_dynamics_frame(now_ns);
    // Before the vehicle's first frame there is nothing to wait for.
    if (state_publication_.at_start(fresh || frames_.feedback().dynamics_ns < 0) && state_writer_ != nullptr)
      state_writer_->publish(vehicle_);
  }

  // One vehicle/state per period all the same: a silent vehicle is the fail-safe's to judge.
  void sense_late(std::int64_t now_ns, bool last_retry) {
    if (!state_publication_.pending()) return;
    if (state_publication_.at_retry(read_dynamics_frame(now_ns), last_retry) && state_writer_ != nullptr)
      state_writer_->publish(vehicle_);
  }

  // Reads the vehicle's frames; true when a new valid dynamics frame was among them.
  bool read_dynamics_frame(std::int64_t now_ns) {
    const std::int64_t before = frames_.feedback().dynamics_ns;
    read_vehicle(now_ns);
    return frames_.feedback().dynamics_ns != before;
  }

  void read_vehicle(std::int64_t now_ns) {
    if (!channel_) return;
    channel_->poll();
    channel_->take([&](const vil::can::CanFrame& f) {
      const auto r = frames_.receive(f, now_ns);
      if (r && r->good && r->message == safety::CanMessage::kPowertrainEnergy)
        publish_energy(frames_.feedback().energy);
    });
    const auto& fb = frames_.feedback();
    vehicle_.sensor_receive_ns(fb.dynamics_ns < 0 ? 0 : fb.dynamics_ns);
    vehicle_.speed_mps(fb.dynamics.vehicle_speed_mps);
    vehicle_.yaw_rate_radps(fb.dynamics.yaw_rate_radps);
    vehicle_.accel_long_mps2(fb.dynamics.accel_long_mps2);
    vehicle_.wheel_speed_fl_mps(fb.wheels.wheel_speed_fl_mps);
    vehicle_.wheel_speed_fr_mps(fb.wheels.wheel_speed_fr_mps);
    vehicle_.wheel_speed_rl_mps(fb.wheels.wheel_speed_rl_mps);
    vehicle_.wheel_speed_rr_mps(fb.wheels.wheel_speed_rr_mps);
    vehicle_.steering_angle_rad(fb.steer.steering_angle_rad);
    vehicle_.brake_pedal_pressed(fb.steer.brake_pedal);
    vehicle_.driver_steering_torque_nm(fb.steer.driver_steer_torque_nm);
  }

  void publish_energy(const dbc::PowertrainEnergy& m) {
    constexpr double kGasolineJPerG = 42'600.0;  // lower heating value of gasoline
    const double battery_w = m.battery_voltage_v * m.battery_current_a;
    const double fuel_w = m.fuel_flow_gps * kGasolineJPerG;
    energy_j_ += (fuel_w + battery_w) * 0.1;
    energy_.fuel_flow_gps(m.fuel_flow_gps);
    energy_.fuel_power_w(fuel_w);
    energy_.battery_voltage_v(m.battery_voltage_v);
    energy_.battery_current_a(m.battery_current_a);
    energy_.battery_power_w(battery_w);
    energy_.cumulative_energy_j(energy_j_);
    energy_writer_->publish(energy_);
  }

  void step(std::int64_t now_ns) {
    const double dt = 1.0 / config_.loop_rate_hz;
    safety::SafetyInputs in;
    in.now_ns = now_ns;
    in.frames = frames_.take_receipts();
    in.vehicle_actuator_fault = frames_.take_actuator_fault();
    in.command = pending_command_;
    pending_command_.reset();
    in.last_heartbeat_ns = last_heartbeat_ns_;
    in.brake_pedal = frames_.feedback().steer.brake_pedal;
    in.vehicle_speed_mps = frames_.feedback().dynamics.vehicle_speed_mps;
    if (frames_.feedback().wheels_seen) in.wheel_speed_mean_mps = frames_.wheel_speed_mean_mps();
    in.engage_request = engage_pending_;
    in.reset_request = reset_pending_;
    engage_pending_ = reset_pending_ = false;  // an operator request is an edge: it acts in this step or not at all
    const auto& st = fail_safe_.step(in);
    for (const auto m : safety::kCanMessages) {
      e2e_errors_[static_cast<std::size_t>(m)] = fail_safe_.can_check(m).errors_total();
    }
    e2e_errors_[kCommandCheck] = fail_safe_.command_check().errors_total();
    if (st.command_accepted) {
      command_ = *in.command;
      command_vehicle_sensor_ns_ = pending_vehicle_sensor_ns_;
      steer_.start(command_.stop_lane);
    }
    if (st.changed) {
      spdlog::info("fail-safe: {} ({})", safety::to_string(st.state), safety::to_string(st.reason));
      if (st.state == safety::SafetyState::kFailsafe) {
        stop_.start(vehicle_.accel_long_mps2());
        ++failsafe_entries_;
        if (!fail_safe_.sensors_trusted(now_ns))
          spdlog::warn("minimal-risk stop: the vehicle's frames are not trusted, the wheel is held straight");
      }
    }
    command_vehicle(now_ns, dt);
    publish_status(now_ns, st);
    if (state_publication_.phase_shift_advised()) {
      runtime_.delay_main_thread_tasks(vil::core::s_to_ns(kLateFramePhaseShift_s));
      ++phase_shifts_;
    }
  }

  void command_vehicle(std::int64_t now_ns, double dt) {
    if (!channel_) return;
    const bool failsafe = fail_safe_.status().state == safety::SafetyState::kFailsafe;
    const bool authority = fail_safe_.has_authority();
    const bool sensors_trusted = fail_safe_.sensors_trusted(now_ns);
    if (sensors_trusted) stop_.track(vehicle_.speed_mps());
    // Stale feedback would wind the controllers up: without it, feedforward only (the yaw rate as commanded).
    const double v = sensors_trusted ? vehicle_.speed_mps() : stop_.speed_estimate_mps();
    const double yaw_rate = sensors_trusted ? vehicle_.yaw_rate_radps() : v * kappa_cmd_;
    // The car's place in its stop lane, dead-reckoned from the last accepted command's.
    const double stop_kappa =
        steer_.step(dt, v, sensors_trusted ? std::optional<double>(vehicle_.yaw_rate_radps()) : std::nullopt);
    double accel = 0.0;
    if (authority) {
      accel = command_.accel_mps2;
      kappa_cmd_ = command_.curvature_1pm;
    } else if (failsafe) {
      accel =
          sensors_trusted ? stop_.step(dt, vehicle_.speed_mps(), steer_.place().offset_m) : stop_.step_open_loop(dt);
      kappa_cmd_ = stop_kappa;
    }
    const double accel_measured = sensors_trusted ? vehicle_.accel_long_mps2() : accel;
    torque_nm_ = (authority || failsafe) ? longitudinal_.step(dt, accel, accel_measured, v) : 0.0;
    angle_rad_ = (authority || failsafe) ? lateral_.step(dt, kappa_cmd_, yaw_rate, v) : 0.0;
    if (!authority && !failsafe) kappa_cmd_ = 0.0;
    if (!authority && !failsafe) longitudinal_.reset(0.0);
    vil::can::CanFrame f;
    if (dbc::encode(dbc::ActCmd{torque_nm_, angle_rad_, authority || failsafe}, tx_counter_++, f).ok() &&
        channel_->send(f) && authority && command_vehicle_sensor_ns_ >= 0) {
      // End-to-end chain: sensor frame taken here -> vehicle/state -> MPC -> control/command -> this frame.
      sensor_to_actuation_.record(now_ns - command_vehicle_sensor_ns_);
      command_vehicle_sensor_ns_ = -1;  // once per command: the first frame that carries it
    }
  }

  void publish_status(std::int64_t now_ns, const safety::SafetyStatus& st) {
    if (st.changed) {
      status_.state(to_msg(st.state));
      status_.reason(safety::to_string(st.reason));
      status_.transitions(st.transitions);
    }
    // Status at 10 Hz and on every transition.
    if (++iteration_ % 10 == 0 || st.changed) {
      status_.wheel_torque_request_nm(torque_nm_);
      status_.steering_angle_request_rad(angle_rad_);
      status_.last_command_age_ns(st.last_command_ns < 0 ? -1 : now_ns - st.last_command_ns);
      for (const auto m : safety::kCanMessages) {
        fill(status_.e2e_checks()[static_cast<std::size_t>(m)], fail_safe_.can_check(m));
      }
      fill(status_.e2e_checks()[kCommandCheck], fail_safe_.command_check());
      status_writer_->publish(status_);
    }
  }

  static void fill(vil::msg::EndToEndCheck& out, const safety::E2eCheck& check) {
    out.state(to_msg(check.state()));
    out.errors_in_window(check.error_count());
    out.errors_total(check.errors_total());
  }

  // The CAN messages' checks, then the control command's.
  static constexpr std::size_t kCommandCheck = safety::kCanMessageCount;
  static constexpr std::size_t kE2eChecks = kCommandCheck + 1;
  // The one process the topic table lets write control/command.
  const std::string command_writer_{vil::dds::find_topic(vil::dds::topic::kControlCommand)->writer};
  NodeRuntime& runtime_;
  ActuatorConfig config_;
  safety::FailSafe fail_safe_;
  safety::MinimalRiskManeuver stop_;
  safety::MinimalRiskSteering steer_;
  double kappa_cmd_ = 0.0;  // the curvature being applied
  vil::control::LongitudinalController longitudinal_;
  vil::control::LateralController lateral_;
  std::unique_ptr<vil::node::CanChannel> channel_;
  bool engage_pending_ = false, reset_pending_ = false;
  safety::VehicleFrames frames_;  // what the sensor task read since the last actuation
  std::optional<safety::CommandSample> pending_command_;
  safety::CommandSample command_;
  vil::core::LateInputRetry state_publication_{false};
  int phase_shifts_ = 0;
  std::int64_t last_heartbeat_ns_ = -1;
  std::int64_t pending_vehicle_sensor_ns_ = -1, command_vehicle_sensor_ns_ = -1;
  vil::metrics::LatencyHistogram sensor_to_actuation_, sensor_to_command_;
  double torque_nm_ = 0.0, angle_rad_ = 0.0, energy_j_ = 0.0;
  std::uint8_t tx_counter_ = 0;
  std::uint64_t iteration_ = 0;
  std::uint64_t failsafe_entries_ = 0;
  std::array<std::uint64_t, kE2eChecks> e2e_errors_{};
  vil::dds::Writer<vil::msg::ActuatorStatus>* status_writer_ = nullptr;
  vil::dds::Writer<vil::msg::VehicleState>* state_writer_ = nullptr;
  vil::dds::Writer<vil::msg::EnergyMeasurement>* energy_writer_ = nullptr;
  vil::msg::ActuatorStatus status_;
  vil::msg::VehicleState vehicle_;
  vil::msg::EnergyMeasurement energy_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vil-actuator: actuator-level controller and fail-safe logic (MicroAutoBox stand-in)"};
  vil::node::ProcessCli cli;
  vil::node::add_process_options(app, cli, "config/actuator.yaml");
  std::string can_override;
  app.add_option("--can-bus", can_override, "CAN bus URI (overrides the file): none, auto, socketcan:<if>, udp:...");
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil-actuator", cli.log_level);
  ActuatorConfig config;
  auto options = vil::node::load_process_config(
      cli, "vil-actuator", "actuator", [&](vil::config::ConfigReader& r) { config = read_actuator_config(r); });
  if (!options) {
    return vil::node::refuse_to_start(options.error());
  }
  if (!can_override.empty()) config.can_bus = can_override;
  return vil::node::run_node<ActuatorNode>(options.value(), config);
}
