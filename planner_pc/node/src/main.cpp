// vil-planner: the rugged PC (paper Sec. V-A): lane selector, trajectory planners, tracking MPC.
#include "actuator.h"
#include "control.h"
#include "localization.h"
#include "plan.h"
#include "plan_worker.hpp"
#include "planner_config.hpp"
#include "planner_inputs.hpp"
#include "spat.h"
#include "vehicle.h"
#include "vil/core/event_pacer.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_cli.hpp"
#include "vil/planner/collision_guard.hpp"
#include "vil/planner/planner_core.hpp"
#include "world.h"

namespace {

using vil::node::NodeRuntime;
namespace vp = vil::planner;
using vil::planner_node::PlannerConfig;
using vil::planner_node::read_planner_config;

// A lane change's way: the OCP's horizon and its overrun allowance (twice
// it, as the planner core's `overdue`), at no less than the speed a lane
// change starts at.
constexpr double kLaneChangeReachS = 2.0 * vp::kHorizonSteps * vp::kHorizonDt_s;
constexpr double kLaneChangeMinSpeedForReachMps = 5.0;

vil::msg::PlannerKind to_msg(vp::PlannerUsed p) {
  switch (p) {
    case vp::PlannerUsed::kLaneKeeping: return vil::msg::PLANNER_LANE_KEEPING;
    case vp::PlannerUsed::kLaneChange: return vil::msg::PLANNER_LANE_CHANGE;
    case vp::PlannerUsed::kLaneKeepingBackup: return vil::msg::PLANNER_LANE_KEEPING_BACKUP;
    case vp::PlannerUsed::kEmergencyStop: return vil::msg::PLANNER_EMERGENCY_STOP;
    case vp::PlannerUsed::kNone: return vil::msg::PLANNER_NONE;
  }
  return vil::msg::PLANNER_NONE;
}

vil::msg::LaneChangeOutcome to_msg(vp::LaneChangeOutcome o) {
  switch (o) {
    case vp::LaneChangeOutcome::kNone: return vil::msg::LC_OUTCOME_NONE;
    case vp::LaneChangeOutcome::kCompleted: return vil::msg::LC_OUTCOME_COMPLETED;
    case vp::LaneChangeOutcome::kGapNotReachable: return vil::msg::LC_OUTCOME_GAP_NOT_REACHABLE;
    case vp::LaneChangeOutcome::kCalledOff: return vil::msg::LC_OUTCOME_CALLED_OFF;
    case vp::LaneChangeOutcome::kSolverFailure: return vil::msg::LC_OUTCOME_SOLVER_FAILURE;
    case vp::LaneChangeOutcome::kSafetyRule: return vil::msg::LC_OUTCOME_SAFETY_RULE;
  }
  return vil::msg::LC_OUTCOME_NONE;
}

vil::msg::PassDecision to_msg(vp::CPass c) {
  return c == vp::CPass::kPass ? vil::msg::PASS : vil::msg::NONPASS;
}

class PlannerNode {
 public:
  PlannerNode(NodeRuntime& runtime, const PlannerConfig& config)
      : runtime_(runtime),
        config_(config),
        core_(config.core),
        mpc_(config.mpc),
        mpc_pacer_(mpc_interval_ns(config, 0.9), mpc_interval_ns(config, 1.5)) {
    guard_.lane_width_m = config.core.road.lane_width_m;
  }
  ~PlannerNode() {
    if (mpc_pacer_.event_runs() > 0) {
      spdlog::info("tracking MPC: {} steps on vehicle/state, {} on the clock", mpc_pacer_.event_runs(),
                   mpc_pacer_.clock_runs());
    }
    if (guard_interventions_ > 0) {
      spdlog::warn("collision guard braked in {} control cycles", guard_interventions_);
    }
  }

  vil::core::Status wire() {
    auto& p = runtime_.participant();
    auto loc = p.reader<vil::msg::Localization>(vil::dds::topic::kLocalization);
    auto world = p.reader<vil::msg::WorldVehicles>(vil::dds::topic::kWorldVehicles);
    auto spat = p.reader<vil::msg::Spat>(vil::dds::topic::kSpat);
    auto status = p.reader<vil::msg::ActuatorStatus>(vil::dds::topic::kActuatorStatus);
    auto vehicle = p.reader<vil::msg::VehicleState>(vil::dds::topic::kVehicleState);
    auto route = p.reader<vil::msg::RouteMap>(vil::dds::topic::kRouteMap);
    if (!vehicle || !route) {
      return !vehicle ? vehicle.error() : route.error();
    }
    route.value().on_message([this](const vil::msg::RouteMap& m, const vil::dds::SampleMeta&) {
      if (!vil::planner_node::take_route(m, road_)) {
        spdlog::error("map/route: {} samples not evenly spaced from s = 0 by {} m; the road is taken as straight",
                      m.samples().size(), m.sample_spacing_m());
        return;
      }
      spdlog::info("map/route: '{}', {} samples every {} m", m.scenario(), m.samples().size(), m.sample_spacing_m());
    });
    // The CAN speed sensor (via the actuator unit) is what the tracking MPC feeds back on.
    mpc_event_driven_ = config_.mpc_on_vehicle_state && runtime_.options().mode == vil::node::TimeMode::kRealtime;
    vehicle.value().on_message([this](const vil::msg::VehicleState& m, const vil::dds::SampleMeta&) {
      sensor_speed_mps_ = m.speed_mps();
      vehicle_sensor_ns_ = m.sensor_receive_ns();
      if (!mpc_event_driven_) return;
      const std::int64_t now = runtime_.clock().now_ns();
      if (mpc_pacer_.on_event(now)) control(now);
    });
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
      vil::planner_node::take_localization(m, inputs_.ego);
      have_ego_ = true;
    });
    world.value().on_message([this](const vil::msg::WorldVehicles& m, const vil::dds::SampleMeta&) {
      vil::planner_node::take_world(m, inputs_.vehicles);
    });
    spat.value().on_message([this](const vil::msg::Spat& m, const vil::dds::SampleMeta&) {
      vil::planner_node::take_spat(m, inputs_.signals);
    });
    // u_k, the input being applied, in the point-mass model's terms: while
    // engaged, the commanded acceleration (control()); the wheel torque the
    // unit requests includes the road load, which the model would read as
    // acceleration (at 9 m/s about +0.11 m/s^2, enough to turn a gentle
    // slow-down's first step into a push). Otherwise (fail-safe braking, manual) that request.
    status.value().on_message([this](const vil::msg::ActuatorStatus& m, const vil::dds::SampleMeta&) {
      actuator_engaged_ = m.state() == vil::msg::ACTUATOR_ENGAGED;
      if (!actuator_engaged_) inputs_.ego.torque_nm = m.wheel_torque_request_nm();
    });
    trajectory_writer_ = traj.value();
    decision_writer_ = decision.value();
    command_writer_ = command.value();
    // Lockstep runs solve in the tick that asked (same seed, same result); real time solves aside.
    if (runtime_.options().mode == vil::node::TimeMode::kRealtime)
      worker_ = std::make_unique<vil::planner_node::PlanWorker>(core_);
    runtime_.add_periodic("planner", config_.planner_rate_hz, [this](std::int64_t now) { plan(now); });
    runtime_.add_periodic("mpc", config_.control_rate_hz, [this](std::int64_t now) {
      if (!mpc_event_driven_ || mpc_pacer_.on_clock(now)) control(now);
    });
    return vil::core::Ok{};
  }

 private:
  static std::int64_t mpc_interval_ns(const PlannerConfig& c, double periods) {
    return vil::core::s_to_ns(periods / c.control_rate_hz);
  }

  void plan(std::int64_t now_ns) {
    if (!have_ego_) {
      return;
    }
    inputs_.time_s = vil::core::ns_to_s(now_ns);
    inputs_.curve_speed_cap_mps = vp::curve_speed_cap_mps(road_, inputs_.ego.s_m, config_.curves);
    const double change_m = std::max(inputs_.ego.speed_mps, kLaneChangeMinSpeedForReachMps) * kLaneChangeReachS;
    inputs_.lanes_ahead = road_.min_lane_count(inputs_.ego.s_m - vp::kEgoLengthM, inputs_.ego.s_m + change_m);
    if (!worker_) {
      install(core_.plan(inputs_), now_ns, inputs_.ego.lane_index);
    } else if (worker_->idle()) {
      worker_->request(inputs_, now_ns);
    } else if (++plans_overrun_ % 10 == 1) {
      spdlog::warn("planner: the previous solve is still running; this cycle is skipped ({} so far)", plans_overrun_);
    }
  }

  // A finished plan: followed from the time its inputs were taken.
  void install(const vp::PlannerOutput& out, std::int64_t inputs_ns, int lane) {
    if (out.planner == vp::PlannerUsed::kEmergencyStop && ++plan_failures_ % 10 == 1) {
      spdlog::warn("planner: lane keeping infeasible ({}); emergency stop plan ({} so far)", out.solver_status,
                   plan_failures_);
    }
    if (out.planner == vp::PlannerUsed::kNone) {
      spdlog::warn("planner: no plan ({}); keeping the previous one", out.solver_status);
    } else {
      plan_ = out.trajectory;
      plan_start_ns_ = inputs_ns;
      plan_lane_ = lane;
    }
    lane_change_failures_ += out.lane_change_failed ? 1 : 0;
    publish_trajectory(out);
    publish_decision(out, lane);
  }

  void publish_trajectory(const vp::PlannerOutput& out) {
    const double w = config_.core.road.lane_width_m;
    trajectory_.planner(to_msg(out.planner));
    trajectory_.target_lane(out.target_lane);
    trajectory_.points().resize(plan_.size());
    for (std::size_t k = 0; k < plan_.size(); ++k) {
      auto& p = trajectory_.points()[k];
      p.t_s(plan_[k].t_s);
      p.s_m(plan_[k].s_m);
      p.x_m(plan_[k].s_m);
      p.y_m((plan_lane_ + 0.5) * w + plan_[k].e_y_m);
      p.heading_rad(plan_[k].heading_rad);
      p.curvature_1pm(plan_[k].curvature_1pm);
      p.speed_mps(plan_[k].speed_mps);
      p.accel_mps2(plan_[k].accel_mps2);
    }
    trajectory_writer_->publish(trajectory_);
  }

  void publish_decision(const vp::PlannerOutput& out, int lane) {
    decision_.current_lane(lane);
    decision_.target_lane(out.decision.target_lane);
    decision_.lane_change(out.decision.lane_change);
    decision_.c_pass(to_msg(out.decision.c_pass));
    decision_.rule(std::string(vp::to_string(out.decision.rule)) + "; planner " + vp::to_string(out.planner) +
                   (out.solver_status.empty() ? "" : " (" + out.solver_status + ")"));
    decision_.lane_change_outcome(to_msg(out.lane_change_outcome));
    decision_.lane_change_committed(out.lane_change_committed);
    decision_.lanes().resize(out.decision.lanes.size());
    for (std::size_t i = 0; i < out.decision.lanes.size(); ++i) {
      const auto& a = out.decision.lanes[i];
      decision_.lanes()[i].lane_index(a.lane_index);
      decision_.lanes()[i].c_pass(to_msg(a.c_pass));
      decision_.lanes()[i].arrival_time_s(std::isfinite(a.arrival_time_s) ? a.arrival_time_s : -1.0);
    }
    decision_writer_->publish(decision_);
  }

  void control(std::int64_t now_ns) {
    if (worker_) {
      if (const auto* r = worker_->take()) install(r->out, r->inputs_ns, r->lane);
    }
    if (plan_.empty()) {
      return;
    }
    const double elapsed = vil::core::ns_to_s(now_ns - plan_start_ns_);
    auto ref = vp::sample_for_mpc(plan_, elapsed, config_.mpc);
    vp::add_road_curvature(ref, road_);
    const double w = config_.core.road.lane_width_m;
    const double index = std::min(elapsed / vp::kHorizonDt_s, static_cast<double>(plan_.size() - 1));
    const auto& here = plan_[static_cast<std::size_t>(index)];
    vp::TrackingState state;
    state.s_m = inputs_.ego.s_m;
    state.v_mps = sensor_speed_mps_.value_or(inputs_.ego.speed_mps);
    state.e_y_m = (inputs_.ego.lane_index - plan_lane_) * w + inputs_.ego.e_y_m - here.e_y_m;
    state.e_psi_rad = inputs_.ego.e_psi_rad - here.heading_rad;
    const auto cmd = mpc_.step(state, ref);
    const auto guarded = vp::guard_acceleration(guard_, inputs_.ego, inputs_.vehicles, cmd.accel_mps2,
                                                vp::GuardLateralPlan{&plan_, plan_lane_, elapsed});
    guard_interventions_ += guarded.intervened ? 1 : 0;
    inputs_.ego.curvature_1pm = cmd.curvature_1pm;
    command_.accel_mps2(guarded.accel_mps2);
    if (actuator_engaged_) inputs_.ego.torque_nm = config_.core.vehicle.torque_for_nm(guarded.accel_mps2);
    command_.curvature_1pm(cmd.curvature_1pm);
    command_.yaw_rate_radps(cmd.yaw_rate_radps);
    command_.trajectory_sequence(trajectory_writer_->last_sequence());
    command_.vehicle_sensor_ns(vehicle_sensor_ns_);
    const auto stop_lane =
        vp::stop_lane_place(inputs_.ego, config_.core.road, config_.core.lane_change.commit_lookahead_s);
    command_.stop_lane_offset_m(stop_lane.offset_m);
    command_.stop_lane_heading_rad(stop_lane.heading_rad);
    command_.road_curvature_1pm(road_.curvature_at(inputs_.ego.s_m));
    command_writer_->publish(command_);
  }

  NodeRuntime& runtime_;
  PlannerConfig config_;
  vp::PlannerCore core_;
  vp::TrackingMpc mpc_;
  vp::RoadProfile road_;
  vil::core::EventPacer mpc_pacer_;
  bool mpc_event_driven_ = false;
  vp::CollisionGuardParams guard_;
  std::uint64_t guard_interventions_ = 0;
  vp::PlannerInputs inputs_;
  bool have_ego_ = false;
  std::optional<double> sensor_speed_mps_;
  bool actuator_engaged_ = false;
  std::vector<vp::PlanPoint2> plan_;
  std::int64_t plan_start_ns_ = 0;
  int plan_lane_ = 0;
  std::uint64_t plan_failures_ = 0;
  std::uint64_t plans_overrun_ = 0;
  std::uint64_t lane_change_failures_ = 0;
  vil::dds::Writer<vil::msg::Trajectory>* trajectory_writer_ = nullptr;
  vil::dds::Writer<vil::msg::LaneDecision>* decision_writer_ = nullptr;
  vil::dds::Writer<vil::msg::ControlCommand>* command_writer_ = nullptr;
  vil::msg::Trajectory trajectory_;
  vil::msg::LaneDecision decision_;
  vil::msg::ControlCommand command_;
  std::int64_t vehicle_sensor_ns_ = -1;
  std::unique_ptr<vil::planner_node::PlanWorker> worker_;  // after core_: stopped before the core goes
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vil-planner: lane selector, trajectory planners and tracking MPC"};
  vil::node::ProcessCli cli;
  vil::node::add_process_options(app, cli, "config/planner.yaml");
  std::string strategy_override;
  app.add_option("--strategy", strategy_override, "a strategy of deploy/config/planner.yaml (overrides the file)")
      ->check(CLI::IsMember(vp::strategy_name_set()));
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil-planner", cli.log_level);
  PlannerConfig config;
  auto options = vil::node::load_process_config(cli, "vil-planner", "planner",
                                                [&](vil::config::ConfigReader& r) { config = read_planner_config(r); });
  if (!options) {
    return vil::node::refuse_to_start(options.error());
  }
  if (!strategy_override.empty()) {
    config.core.strategy = *vp::parse_strategy(strategy_override);
  }
  spdlog::info("strategy {}", vp::to_string(config.core.strategy));
  return vil::node::run_node<PlannerNode>(options.value(), config);
}
