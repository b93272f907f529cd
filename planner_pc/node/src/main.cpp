// vil-planner: the rugged PC (paper Sec. V-A): lane selector, trajectory planners, tracking MPC.
#include "actuator.h"
#include "control.h"
#include "localization.h"
#include "plan.h"
#include "spat.h"
#include "vil/log/log.hpp"
#include "vil/node/node_cli.hpp"
#include "vil/planner/cruise_plan.hpp"
#include "world.h"

namespace {

using vil::node::NodeRuntime;

struct PlannerConfig {
  double planner_rate_hz = 1.0;
  double control_rate_hz = 20.0;
  double speed_limit_mps = 13.9;
  double speed_gain_1ps = 0.5;
  vil::planner::CruiseLimits limits;
};

PlannerConfig read_planner_config(vil::config::ConfigReader& r) {
  PlannerConfig c;
  c.planner_rate_hz = r.number("planner_rate_hz", 0.1, 20.0);
  c.control_rate_hz = r.number("control_rate_hz", 1.0, 200.0);
  c.speed_limit_mps = r.number("speed_limit_mps", 1.0, 40.0);
  c.speed_gain_1ps = r.number("speed_gain_1ps", 0.0, 10.0);
  c.limits.accel_max_mps2 = r.number("accel_max_mps2", 0.1, 5.0);
  c.limits.decel_max_mps2 = r.number("decel_max_mps2", 0.1, 10.0);
  return c;
}

class PlannerNode {
 public:
  PlannerNode(NodeRuntime& runtime, const PlannerConfig& config) : runtime_(runtime), config_(config) {}

  vil::core::Status wire() {
    auto& p = runtime_.participant();
    auto loc = p.reader<vil::msg::Localization>(vil::dds::topic::kLocalization);
    auto world = p.reader<vil::msg::WorldVehicles>(vil::dds::topic::kWorldVehicles);
    auto spat = p.reader<vil::msg::Spat>(vil::dds::topic::kSpat);
    auto status = p.reader<vil::msg::ActuatorStatus>(vil::dds::topic::kActuatorStatus);
    auto traj = p.writer<vil::msg::Trajectory>(vil::dds::topic::kTrajectory);
    auto decision = p.writer<vil::msg::LaneDecision>(vil::dds::topic::kLaneDecision);
    auto command = p.writer<vil::msg::ControlCommand>(vil::dds::topic::kControlCommand);
    for (const vil::core::Error* e :
         {loc ? nullptr : &loc.error(), world ? nullptr : &world.error(), spat ? nullptr : &spat.error(),
          status ? nullptr : &status.error(), traj ? nullptr : &traj.error(), decision ? nullptr : &decision.error(),
          command ? nullptr : &command.error()}) {
      if (e != nullptr) {
        return *e;
      }
    }
    loc.value().on_message([this](const vil::msg::Localization& m, const vil::dds::SampleMeta&) {
      ego_ = {m.s_m(), m.speed_mps(), m.lane_index()};
      have_ego_ = true;
    });
    trajectory_writer_ = traj.value();
    decision_writer_ = decision.value();
    command_writer_ = command.value();
    runtime_.add_periodic("planner", config_.planner_rate_hz, [this](std::int64_t now) { plan(now); });
    runtime_.add_periodic("mpc", config_.control_rate_hz, [this](std::int64_t now) { control(now); });
    return vil::core::Ok{};
  }

 private:
  void plan(std::int64_t now_ns) {
    if (!have_ego_) {
      return;
    }
    plan_ = vil::planner::plan_cruise(ego_, config_.speed_limit_mps, config_.limits);
    plan_start_ns_ = now_ns;
    have_plan_ = true;
    trajectory_.planner(vil::msg::PLANNER_LANE_KEEPING);
    trajectory_.target_lane(ego_.lane_index);
    trajectory_.points().resize(plan_.size());
    for (std::size_t k = 0; k < plan_.size(); ++k) {
      auto& p = trajectory_.points()[k];
      p.t_s(plan_[k].t_s);
      p.s_m(plan_[k].s_m);
      p.x_m(plan_[k].s_m);
      p.speed_mps(plan_[k].speed_mps);
      p.accel_mps2(plan_[k].accel_mps2);
    }
    trajectory_writer_->publish(trajectory_);
    decision_.current_lane(ego_.lane_index);
    decision_.target_lane(ego_.lane_index);
    decision_.lane_change(false);
    decision_.c_pass(vil::msg::NONPASS);
    decision_.rule("keep: lane selector not implemented yet");
    decision_writer_->publish(decision_);
  }

  void control(std::int64_t now_ns) {
    if (!have_plan_) {
      return;
    }
    const double t_s = vil::core::ns_to_s(now_ns - plan_start_ns_);
    command_.accel_mps2(vil::planner::track_plan_accel(plan_, t_s, ego_.speed_mps, config_.speed_gain_1ps));
    command_.curvature_1pm(0.0);
    command_.yaw_rate_radps(0.0);
    command_.trajectory_sequence(trajectory_writer_->last_sequence());
    command_writer_->publish(command_);
  }

  NodeRuntime& runtime_;
  PlannerConfig config_;
  vil::planner::EgoState ego_;
  bool have_ego_ = false;
  vil::planner::SpeedPlan plan_{};
  std::int64_t plan_start_ns_ = 0;
  bool have_plan_ = false;
  vil::dds::Writer<vil::msg::Trajectory>* trajectory_writer_ = nullptr;
  vil::dds::Writer<vil::msg::LaneDecision>* decision_writer_ = nullptr;
  vil::dds::Writer<vil::msg::ControlCommand>* command_writer_ = nullptr;
  vil::msg::Trajectory trajectory_;
  vil::msg::LaneDecision decision_;
  vil::msg::ControlCommand command_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vil-planner: lane selector, trajectory planners and tracking MPC"};
  vil::node::ProcessCli cli;
  vil::node::add_process_options(app, cli, "config/planner.yaml");
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil-planner", cli.log_level);
  PlannerConfig config;
  auto options = vil::node::load_process_config(cli, "vil-planner", "planner",
                                                [&](vil::config::ConfigReader& r) { config = read_planner_config(r); });
  if (!options) {
    return vil::node::refuse_to_start(options.error());
  }
  return vil::node::run_node<PlannerNode>(options.value(), config);
}
