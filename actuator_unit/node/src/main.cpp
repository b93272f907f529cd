// vil-actuator: the MicroAutoBox II (paper Sec. V-A): actuator controller and fail-safe logic.
#include "actuator.h"
#include "control.h"
#include "plan.h"
#include "vil/actuator/command_monitor.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_cli.hpp"

namespace {

using vil::node::NodeRuntime;

struct ActuatorConfig {
  double loop_rate_hz = 100.0;
  vil::actuator::CommandEnvelope envelope;
};

ActuatorConfig read_actuator_config(vil::config::ConfigReader& r) {
  ActuatorConfig c;
  c.loop_rate_hz = r.number("loop_rate_hz", 10.0, 2000.0);
  c.envelope.timeout_ns = vil::core::s_to_ns(r.number("command_timeout_s", 0.01, 5.0));
  c.envelope.accel_min_mps2 = r.number("accel_min_mps2", -15.0, 0.0);
  c.envelope.accel_max_mps2 = r.number("accel_max_mps2", 0.0, 10.0);
  c.envelope.curvature_abs_max_1pm = r.number("curvature_abs_max_1pm", 0.0, 1.0);
  return c;
}

class ActuatorNode {
 public:
  ActuatorNode(NodeRuntime& runtime, const ActuatorConfig& config)
      : runtime_(runtime), config_(config), monitor_(config.envelope) {}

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
      const auto verdict =
          monitor_.on_command({m.accel_mps2(), m.curvature_1pm(), m.header().source_stamp_ns()}, meta.receive_ns);
      rejected_ += verdict == vil::actuator::CommandVerdict::kAccepted ? 0 : 1;
    });
    status_writer_ = status.value();
    status_.state(vil::msg::ACTUATOR_INIT);
    status_.reason(monitor_.reason());
    runtime_.add_periodic("actuator", config_.loop_rate_hz, [this](std::int64_t now) { step(now); });
    return vil::core::Ok{};
  }

 private:
  void step(std::int64_t now_ns) {
    if (monitor_.update(now_ns)) {
      status_.state(monitor_.state() == vil::actuator::MonitorState::kReady ? vil::msg::ACTUATOR_READY
                                                                            : vil::msg::ACTUATOR_INIT);
      status_.reason(monitor_.reason());
      status_.transitions(status_.transitions() + 1);
    }
    // Status at 10 Hz: every tenth loop iteration, and on every transition.
    if (++iteration_ % 10 == 0 || status_.transitions() != published_transitions_) {
      status_.last_command_age_ns(monitor_.command_age_ns(now_ns));
      status_writer_->publish(status_);
      published_transitions_ = status_.transitions();
    }
  }

  NodeRuntime& runtime_;
  ActuatorConfig config_;
  vil::actuator::CommandMonitor monitor_;
  std::uint64_t rejected_ = 0;
  std::uint64_t iteration_ = 0;
  std::uint32_t published_transitions_ = 0;
  vil::dds::Writer<vil::msg::ActuatorStatus>* status_writer_ = nullptr;
  vil::msg::ActuatorStatus status_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vil-actuator: actuator-level controller and fail-safe logic (MicroAutoBox stand-in)"};
  vil::node::ProcessCli cli;
  vil::node::add_process_options(app, cli, "config/actuator.yaml");
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil-actuator", cli.log_level);
  ActuatorConfig config;
  auto options = vil::node::load_process_config(
      cli, "vil-actuator", "actuator", [&](vil::config::ConfigReader& r) { config = read_actuator_config(r); });
  if (!options) {
    return vil::node::refuse_to_start(options.error());
  }
  return vil::node::run_node<ActuatorNode>(options.value(), config);
}
