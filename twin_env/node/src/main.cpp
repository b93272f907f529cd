// vil-twin: the virtual environment (paper Sec. V-B) and, in lockstep mode, the time master.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "localization.h"
#include "route.h"
#include "spat.h"
#include "vil/artifacts/twin_summary.hpp"
#include "vil/core/latest_value.hpp"
#include "vil/log/log.hpp"
#include "vil/node/can_channel.hpp"
#include "vil/node/node_cli.hpp"
#include "vil/twin/scenario.hpp"
#include "vil/twin/sumo_world.hpp"
#include "vil/twin/vehicle_can_link.hpp"
#include "world.h"

namespace {

using vil::node::NodeRuntime;

// The scenarios' SUMO inputs (demand, additional files); their networks are built into VIL_SCENARIO_BUILD_DIR.
constexpr const char* kScenarioDir = VIL_DEPLOY_DIR "/scenarios";
// The planner's map of the route: a sample of its curvature and lanes every this many metres.
constexpr double kRouteSampleSpacingM = 1.0;
using vil::twin::kMaxDemandScale;
using vil::twin::kMinDemandScale;

vil::msg::TurnSignal to_msg(vil::twin::TurnSignal s) {
  switch (s) {
    case vil::twin::TurnSignal::kLeft: return vil::msg::TURN_SIGNAL_LEFT;
    case vil::twin::TurnSignal::kRight: return vil::msg::TURN_SIGNAL_RIGHT;
    case vil::twin::TurnSignal::kHazard: return vil::msg::TURN_SIGNAL_HAZARD;
    case vil::twin::TurnSignal::kNone: break;
  }
  return vil::msg::TURN_SIGNAL_NONE;
}

// The ego's fix (the `localization` section).
struct LocalizationConfig {
  double rate_hz{};
  double position_noise_m{};   // standard deviation on s and the lateral position
  double heading_noise_rad{};  // standard deviation on the heading
};

// The `twin` section, key for field; each value's one default is twin.yaml's.
struct TwinConfig {
  std::string scenario;  // its path, resolved against deploy/
  std::uint64_t seed{};
  double demand_scale{};
  double lockstep_step_s{};
  double spat_rate_hz{};
  LocalizationConfig localization;
  double vehicle_range_m{};
  std::string vehicle_link;  // "none": the twin drives the ego at constant speed; "can": virtual vehicle on CAN
  std::string can_bus;
  bool end_run_at_route_end{};
  double vehicle_rate_hz{};
  // Real time: the SUMO step (and its world/vehicles and spat) starts this far
  // into the vehicle's period, so that localization, sent right after the
  // vehicle step on its own thread, never competes with it for a core.
  double world_phase_s{};
  vil::twin::SumoLaunch sumo;
  // From the command line (--summary), not the YAML.
  std::string summary_path;

  vil::twin::TrafficDraw traffic() const { return {seed, demand_scale}; }
};

TwinConfig read_twin_config(vil::config::ConfigReader& twin) {
  TwinConfig c;
  const std::string scenario = twin.text("scenario");
  c.scenario = scenario.empty() || scenario.front() == '/' ? scenario : std::string(VIL_DEPLOY_DIR) + "/" + scenario;
  c.seed = static_cast<std::uint64_t>(twin.integer("seed", 0, INT32_MAX));
  c.demand_scale = twin.number("demand_scale", kMinDemandScale, kMaxDemandScale);
  c.lockstep_step_s = twin.number("lockstep_step_s", 0.001, 0.1);
  c.spat_rate_hz = twin.number("spat_rate_hz", 0.5, 100.0);
  auto loc = twin.section("localization");
  c.localization.rate_hz = loc.number("rate_hz", 1.0, 1000.0);
  c.localization.position_noise_m = loc.number("position_noise_m", 0.0, 5.0);
  c.localization.heading_noise_rad = loc.number("heading_noise_rad", 0.0, 0.5);
  c.vehicle_range_m = twin.number("vehicle_range_m", 10.0, 2000.0);
  c.vehicle_link = twin.choice("vehicle_link", {"none", "can"});
  c.can_bus = twin.text("can_bus");
  c.end_run_at_route_end = twin.flag("end_run_at_route_end");
  c.vehicle_rate_hz = twin.number("vehicle_rate_hz", 10.0, 1000.0);
  c.world_phase_s = twin.number("world_phase_s", 0.0, 0.9 / c.vehicle_rate_hz);
  auto sumo = twin.section("sumo");
  c.sumo.backend = sumo.choice("backend", {"libsumo", "libtraci"});
  c.sumo.binary = sumo.text("binary");
  c.sumo.host = sumo.text("host");
  c.sumo.port = static_cast<int>(sumo.integer("port", 0, 65535));
  return c;
}

vil::msg::SignalPhase to_msg(vil::twin::SignalPhase p) {
  switch (p) {
    case vil::twin::SignalPhase::kRed: return vil::msg::PHASE_RED;
    case vil::twin::SignalPhase::kYellow: return vil::msg::PHASE_YELLOW;
    case vil::twin::SignalPhase::kGreen: return vil::msg::PHASE_GREEN;
  }
  return vil::msg::PHASE_UNAVAILABLE;
}

vil::twin::SignalPhase from_msg(vil::msg::SignalPhase p) {
  switch (p) {
    case vil::msg::PHASE_GREEN: return vil::twin::SignalPhase::kGreen;
    case vil::msg::PHASE_YELLOW: return vil::twin::SignalPhase::kYellow;
    default: return vil::twin::SignalPhase::kRed;
  }
}

// Wires the SUMO world and the virtual vehicle to DDS and CAN: localization
// and world/vehicles at every SUMO step, SPaT at its rate, CAN at the vehicle rate.
// SUMO started (or reached) as twin.sumo says, on the scenario's inputs.
vil::core::Result<std::unique_ptr<vil::twin::SumoBridge>> open_scenario_sumo(const TwinConfig& config,
                                                                             const vil::twin::Scenario& scenario) {
  vil::twin::SumoLaunch launch = config.sumo;
  launch.args = vil::twin::sumo_options(scenario, config.traffic(), kScenarioDir, VIL_SCENARIO_BUILD_DIR);
  return vil::twin::open_sumo(launch);
}

class TwinNode {
 public:
  TwinNode(NodeRuntime& runtime, const TwinConfig& config, vil::twin::Scenario scenario)
      : runtime_(runtime), config_(config), scenario_(std::move(scenario)) {}
  ~TwinNode() { write_summary(); }

  vil::core::Status wire() {
    if (auto ok = open_world(); !ok) {
      return ok;
    }
    auto& p = runtime_.participant();
    auto loc = p.writer<vil::msg::Localization>(vil::dds::topic::kLocalization);
    auto world = p.writer<vil::msg::WorldVehicles>(vil::dds::topic::kWorldVehicles);
    auto spat = p.writer<vil::msg::Spat>(vil::dds::topic::kSpat);
    auto route = p.writer<vil::msg::RouteMap>(vil::dds::topic::kRouteMap);
    if (!loc || !world || !spat || !route) {
      return vil::core::make_error(!loc     ? loc.error().message
                                   : !world ? world.error().message
                                   : !spat  ? spat.error().message
                                            : route.error().message);
    }
    route_writer_ = route.value();
    localization_writer_ = loc.value();
    world_writer_ = world.value();
    spat_writer_ = spat.value();
    ego_ = {scenario_.ego.start_s_m, (scenario_.ego.lane + 0.5) * world_->frame().lane_width_m, 0.0,
            scenario_.ego.speed_mps};
    world_ego_ = ego_;
    ego_to_world_.publish(ego_);
    if (config_.vehicle_link == "can") {
      if (auto ok = wire_vehicle(); !ok) {
        return ok;
      }
    }
    spat_.signals().resize(world_->signals().size());
    if (auto ok = wire_actual_lights(); !ok) {
      return ok;
    }
    // Lockstep runs a tick's tasks in registration order: a phase would move them to the next tick.
    const std::int64_t world_phase_ns =
        runtime_.options().mode == vil::node::TimeMode::kRealtime ? vil::core::s_to_ns(config_.world_phase_s) : 0;
    // Real time: the SUMO step and its outputs run on a thread of their own,
    // so that the main thread takes every sample (heartbeats, spat/actual) as
    // it arrives, not after a step. The step itself runs one priority below
    // (step_world), its outputs at the twin's.
    runtime_.add_periodic(
        "world", 1.0 / world_->step_s(), [this](std::int64_t now) { step_world(now); }, world_phase_ns, kWorldThread);
    runtime_.add_periodic(
        "spat", config_.spat_rate_hz, [this](std::int64_t now) { publish_spat(now); }, world_phase_ns, kWorldThread);
    // Localization reads the ego's truth: it runs where the vehicle is stepped
    // (without a CAN link, in the world step).
    runtime_.add_periodic(
        "localization", config_.localization.rate_hz, [this](std::int64_t /*now*/) { publish_localization(); }, 0,
        channel_ ? kVehicleThread : kWorldThread);
    return vil::core::Ok{};
  }

 private:
  struct EgoPose {
    double s_m, y_route_m, heading_rad, speed_mps;
  };

  vil::core::Status open_world() {
    auto sumo = open_scenario_sumo(config_, scenario_);
    if (!sumo) {
      return sumo.error();
    }
    vil::twin::SumoWorldOptions options;
    options.vehicle_range_m = config_.vehicle_range_m;
    options.stop_requested = [] { return vil::node::stop_requested(); };
    options.on_warm_up = [this] {
      spdlog::info("SUMO warm-up: {:.0f} s of traffic before the ego enters", scenario_.warmup_s);
    };
    auto world = vil::twin::SumoWorld::start(scenario_, std::move(sumo.value()), options);
    if (!world) {
      return world.error();
    }
    world_ = std::move(world.value());
    spdlog::info(
        "SUMO ({}) network '{}': {} lanes, {} signal groups on the route, ego in after {:.0f} s warm-up and {:.1f} s "
        "waiting for a gap",
        config_.sumo.backend, scenario_.network, world_->frame().lane_count, world_->signals().size(),
        scenario_.warmup_s, world_->entry_wait_s());
    return vil::core::Ok{};
  }

  // Actual intersections follow spat/actual from the DSRC adapter (real-time
  // mode only: the adapter is outside the lockstep, so its samples cannot be
  // ordered into ticks; in lockstep the lights run their SUMO programme).
  vil::core::Status wire_actual_lights() {
    for (const auto& x : scenario_.intersections) {
      if (x.actual) {
        actual_.push_back({x.id, {}, 0, true, false, ""});
      }
    }
    if (actual_.empty()) {
      return vil::core::Ok{};
    }
    if (runtime_.options().mode == vil::node::TimeMode::kLockstep) {
      spdlog::warn(
          "{} actual intersection(s): in lockstep mode they run their SUMO programme (spat/actual is "
          "followed in real-time mode)",
          actual_.size());
      actual_.clear();
      return vil::core::Ok{};
    }
    auto reader = runtime_.participant().reader<vil::msg::Spat>(vil::dds::topic::kSpatActual);
    if (!reader) {
      return reader.error();
    }
    reader.value().on_message([this](const vil::msg::Spat& m, const vil::dds::SampleMeta&) {
      actual_received_.report = m;
      ++actual_received_.count;
      actual_feed_.publish(actual_received_);
    });
    for (auto& a : actual_) {
      a.last_valid_ns = runtime_.clock().now_ns();  // one stale period of grace from the start
    }
    spdlog::info("{} actual intersection(s) follow spat/actual", actual_.size());
    return vil::core::Ok{};
  }

  struct ActualLight {
    std::string id;
    std::vector<vil::twin::ReportedLink> pending;
    std::int64_t last_valid_ns;
    bool available;
    bool has_pending;
    std::string last_error;
  };

  void take_actual(const vil::msg::Spat& m) {
    for (auto& a : actual_) {
      a.pending.clear();
      for (const auto& s : m.signals()) {
        if (s.intersection_id() == a.id && s.available() && s.phase() != vil::msg::PHASE_UNAVAILABLE) {
          a.pending.push_back({s.signal_group() - 1, from_msg(s.phase()), s.remaining_s()});
        }
      }
      a.has_pending = !a.pending.empty();
    }
  }

  // Before each SUMO step: apply the latest report of every actual light, and
  // mark a light whose feed has been silent for kActualStaleNs unavailable.
  void follow_actual_lights(std::int64_t now_ns) {
    if (actual_.empty()) return;
    const auto& latest = actual_feed_.read();
    if (latest.count != actual_taken_) {
      actual_taken_ = latest.count;
      take_actual(latest.report);
    }
    for (auto& a : actual_) {
      if (a.has_pending) {
        a.has_pending = false;
        if (auto ok = world_->follow_actual(a.id, a.pending); ok) {
          a.last_valid_ns = now_ns;
          a.last_error.clear();
        } else if (ok.error().message != a.last_error) {
          a.last_error = ok.error().message;
          spdlog::warn("spat/actual: {}", a.last_error);
        }
      }
      const bool fresh = now_ns - a.last_valid_ns <= kActualStaleNs;
      if (fresh != a.available) {
        a.available = fresh;
        world_->set_available(a.id, fresh);
        if (fresh) {
          spdlog::info("spat/actual: intersection {} feed is back; its SPaT is available", a.id);
        } else {
          spdlog::warn(
              "spat/actual: no valid message for intersection {} for {:.1f} s: its SPaT is unavailable, "
              "the light keeps its last programme",
              a.id, vil::core::ns_to_s(now_ns - a.last_valid_ns));
        }
      }
    }
  }

  vil::core::Status wire_vehicle() {
    const auto uri = vil::node::resolve_can_uri(config_.can_bus, runtime_.options().domain_id, true);
    auto bus = vil::can::open_can_bus(uri);
    if (!bus) {
      return bus.error();
    }
    channel_ = std::make_unique<vil::node::CanChannel>("vehicle", std::move(bus.value()));
    runtime_.add_lockstep_link(channel_.get());
    vil::twin::VehicleTruth start;
    start.x_m = ego_.s_m;
    start.y_m = ego_.y_route_m;
    start.speed_mps = ego_.speed_mps;
    link_.reset(start);
    link_.set_road(&world_->frame().lane0_centre, 0.5 * world_->frame().lane_width_m);
    received_.reserve(64);
    to_send_.reserve(8);
    // Its own thread in real time: a slow SUMO step must not hold back the
    // vehicle's CAN frames (the actuator unit's receive timeout is 50 ms).
    runtime_.add_periodic(
        "vehicle", config_.vehicle_rate_hz, [this](std::int64_t now) { step_vehicle(now); }, 0, kVehicleThread);
    spdlog::info("virtual vehicle on CAN bus {}", uri);
    return vil::core::Ok{};
  }

  void step_vehicle(std::int64_t now_ns) {
    channel_->poll();
    received_.clear();
    channel_->take([this](const vil::can::CanFrame& f) { received_.push_back(f); });
    to_send_.clear();
    const bool energy = (vehicle_steps_++ % 10) == 0;
    link_.step(now_ns, 1.0 / config_.vehicle_rate_hz, received_, to_send_, energy);
    for (const auto& f : to_send_) {
      (void)channel_->send(f);
    }
    const auto& truth = link_.truth();
    ego_ = {truth.x_m, truth.y_m, truth.heading_rad, truth.speed_mps};
    ego_to_world_.publish(ego_);
  }

  void step_world(std::int64_t now_ns) {
    if (channel_) {
      world_ego_ = ego_to_world_.read();
    } else {
      if (started_) ego_.s_m += ego_.speed_mps * (vil::core::ns_to_s(now_ns) - last_step_s_);
      world_ego_ = ego_;
    }
    if (!started_) publish_route();
    started_ = true;
    last_step_s_ = vil::core::ns_to_s(now_ns);
    follow_actual_lights(now_ns);
    world_->set_ego_pose(world_ego_.s_m, world_ego_.y_route_m, world_ego_.heading_rad);
    vil::core::Status ok = vil::core::Ok{};
    if (!vil::node::run_one_priority_below([&] { ok = world_->step(); }) && !priority_warned_) {
      priority_warned_ = true;
      spdlog::warn("realtime: the SUMO step could not run one priority below the twin's (the kernel refused)");
    }
    if (!ok) {
      spdlog::error("SUMO: {}; stopping the run", ok.error().message);
      vil::node::request_stop();
      return;
    }
    if (world_->ego_finished() && !finish_logged_) {
      finish_logged_ = true;
      spdlog::info("ego reached the end of its route (s = {:.0f} m) at t = {:.1f} s", world_ego_.s_m, last_step_s_);
      if (config_.end_run_at_route_end) {
        runtime_.request_finish();
      }
    }
    publish_vehicles();
  }

  // Once, with the first step: the planner's map of the route.
  void publish_route() {
    vil::msg::RouteMap m;
    m.scenario(scenario_.name);
    m.lane_width_m(world_->frame().lane_width_m);
    m.sample_spacing_m(kRouteSampleSpacingM);
    for (const auto& st : world_->route_stations(kRouteSampleSpacingM)) {
      vil::msg::RouteSample r;
      r.s_m(st.s_m);
      r.curvature_1pm(st.curvature_1pm);
      r.heading_rad(st.heading_rad);
      r.lane_count(st.lane_count);
      m.samples().push_back(r);
    }
    route_writer_->publish(m);
  }

  // dGPS-like fix of the ego: its true pose plus white noise of the configured size.
  void publish_localization() {
    const auto& frame = world_->frame();
    const double s = ego_.s_m + config_.localization.position_noise_m * gauss_(noise_rng_);
    const double y = ego_.y_route_m + config_.localization.position_noise_m * gauss_(noise_rng_);
    const double heading = ego_.heading_rad + config_.localization.heading_noise_rad * gauss_(noise_rng_);
    const auto pose = vil::twin::route_pose(frame, s, y, heading);
    const auto map = vil::twin::to_sumo(frame, s, y, heading);
    localization_.x_m(map.x_m);
    localization_.y_m(map.y_m);
    const double map_heading = vil::twin::map_heading_rad(frame, s, heading);
    localization_.heading_rad(map_heading);
    if (const auto& geo = world_->geodesy()) {
      const auto fix = geo->fix({map.x_m, map.y_m}, map_heading);
      localization_.geodetic(true);
      localization_.latitude_deg(fix.geo.lat_deg);
      localization_.longitude_deg(fix.geo.lon_deg);
      localization_.course_rad(fix.course_rad);
    }
    localization_.speed_mps(ego_.speed_mps);
    localization_.s_m(s);
    localization_.lane_index(pose.lane_index);
    localization_.e_y_m(pose.lateral_offset_m);
    localization_.e_psi_rad(heading);
    if (channel_) {
      localization_.accel_mps2(link_.truth().accel_mps2);
      localization_.yaw_rate_radps(link_.truth().yaw_rate_radps);
    }
    localization_writer_->publish(localization_);
  }

  void publish_vehicles() {
    const auto& near = world_->vehicles();
    auto& out = world_msg_.vehicles();
    out.resize(near.size());
    for (std::size_t i = 0; i < near.size(); ++i) {
      const auto& v = near[i];
      out[i].id(v.id);
      out[i].lane_index(v.lane_index);
      out[i].s_m(v.s_m);
      out[i].lateral_offset_m(v.lateral_offset_m);
      out[i].speed_mps(v.speed_mps);
      out[i].accel_mps2(v.accel_mps2);
      out[i].length_m(v.length_m);
      out[i].width_m(v.width_m);
      out[i].x_m(v.x_m);
      out[i].y_m(v.y_m);
      out[i].heading_rad(v.heading_rad);
      out[i].turn_signal(to_msg(v.turn_signal));
    }
    world_writer_->publish(world_msg_);
  }

  void publish_spat(std::int64_t /*now_ns*/) {
    const auto& signals = world_->signals();
    for (std::size_t i = 0; i < signals.size(); ++i) {
      const auto& timing = signals[i].timing;
      auto& s = spat_.signals()[i];
      s.intersection_id(signals[i].intersection->id);
      s.signal_group(signals[i].group.signal_group);
      s.stop_line_s_m(signals[i].stop_line_s_m);
      s.lane_indices(signals[i].group.lane_indices);
      s.available(signals[i].available);
      s.phase(to_msg(timing.phase));
      s.remaining_s(timing.remaining_s);
      s.next_phases().resize(timing.next.size());
      for (std::size_t k = 0; k < timing.next.size(); ++k) {
        s.next_phases()[k].phase(to_msg(timing.next[k].phase));
        s.next_phases()[k].duration_s(timing.next[k].duration_s);
      }
    }
    spat_writer_->publish(spat_);
  }

  // What the run did in SUMO, for operators and tests: collisions, emergency braking, the ego's trip.
  void write_summary() const {
    if (!world_) {
      return;
    }
    const auto& c = world_->counters();
    spdlog::info(
        "SUMO summary: {} steps, {} collisions ({} with the ego), {} emergency-braking vehicle-steps, "
        "ego at s = {:.1f} m{}",
        c.steps, c.collisions, c.ego_collisions, c.emergency_braking, ego_.s_m,
        world_->ego_finished() ? " (route complete)" : "");
    for (const auto& [t, col] : world_->collision_log()) {
      spdlog::warn("SUMO collision at t = {:.1f} s: {} ({:.1f} m/s) into {} ({:.1f} m/s), {} on {} at {:.1f} m", t,
                   col.collider, col.collider_speed_mps, col.victim, col.victim_speed_mps, col.type, col.lane_id,
                   col.position_m);
    }
    if (config_.summary_path.empty()) {
      return;
    }
    const vil::artifacts::TwinSummary summary{scenario_.name,        config_.seed,     config_.demand_scale, c.steps,
                                              c.collisions,          c.ego_collisions, c.emergency_braking,  ego_.s_m,
                                              world_->ego_finished()};
    if (auto ok = vil::artifacts::write_twin_summary(config_.summary_path, summary); !ok) {
      spdlog::error("summary: {}", ok.error().message);
    }
  }

  static constexpr std::int64_t kActualStaleNs = 1'000'000'000;  // the DSRC feed's stale limit

  NodeRuntime& runtime_;
  std::vector<ActualLight> actual_;
  TwinConfig config_;
  vil::twin::Scenario scenario_;
  std::unique_ptr<vil::twin::SumoWorld> world_;
  static constexpr const char* kVehicleThread = "vehicle";
  static constexpr const char* kWorldThread = "world";
  // spat/actual, from the main thread (its reader) to the world step's; count: reports received so far.
  struct ActualReport {
    std::uint64_t count = 0;
    vil::msg::Spat report;
  };
  ActualReport actual_received_;
  vil::core::LatestValue<ActualReport> actual_feed_;
  std::uint64_t actual_taken_ = 0;
  // The ego's pose where the vehicle is stepped (the vehicle thread with a
  // CAN link, else the world step), and the copy the world step works from.
  EgoPose ego_{};
  EgoPose world_ego_{};
  vil::core::LatestValue<EgoPose> ego_to_world_;
  std::mt19937_64 noise_rng_{config_.seed ^ 0x9e3779b97f4a7c15ULL};
  std::normal_distribution<double> gauss_{0.0, 1.0};
  vil::twin::VehicleCanLink link_{vil::twin::VehicleParams{}, vil::twin::VehicleLinkParams{}};
  std::unique_ptr<vil::node::CanChannel> channel_;
  std::vector<vil::can::CanFrame> received_, to_send_;
  std::uint64_t vehicle_steps_ = 0;
  bool started_ = false;
  bool finish_logged_ = false;
  bool priority_warned_ = false;
  double last_step_s_ = 0.0;
  vil::dds::Writer<vil::msg::Localization>* localization_writer_ = nullptr;
  vil::dds::Writer<vil::msg::WorldVehicles>* world_writer_ = nullptr;
  vil::dds::Writer<vil::msg::Spat>* spat_writer_ = nullptr;
  vil::dds::Writer<vil::msg::RouteMap>* route_writer_ = nullptr;
  vil::msg::Localization localization_;
  vil::msg::WorldVehicles world_msg_;
  vil::msg::Spat spat_;
};

// The scenario's route and lights in SUMO, loaded but never stepped.
vil::core::Status check_route(const TwinConfig& config, const vil::twin::Scenario& scenario) {
  auto sumo = open_scenario_sumo(config, scenario);
  if (!sumo) {
    return sumo.error();
  }
  return vil::twin::SumoWorld::check(scenario, std::move(sumo.value()));
}

}  // namespace

int main(int argc, char** argv) {
  // Before anything slow (the SUMO warm-up can take seconds): SIGTERM always finds the handler.
  vil::node::install_stop_signal_handlers();
  CLI::App app{"vil-twin: digital twin (world, traffic, signals, SPaT) and lockstep time master"};
  vil::node::ProcessCli cli;
  vil::node::add_process_options(app, cli, "config/twin.yaml");
  std::string scenario_override;
  std::int64_t seed_override = -1;
  double demand_scale_override = -1.0;
  app.add_option("--scenario", scenario_override, "scenario YAML (overrides twin.scenario)");
  app.add_option("--seed", seed_override, "traffic seed (overrides twin.seed)")
      ->check(vil::node::non_negative_number());
  app.add_option("--demand-scale", demand_scale_override,
                 "SUMO's scale of the scenario's demand (overrides twin.demand_scale)")
      ->check(CLI::Range(kMinDemandScale, kMaxDemandScale));
  std::string vehicle_link_override;
  app.add_option("--vehicle-link", vehicle_link_override, "none|can (overrides twin.vehicle_link)")
      ->check(CLI::IsMember({"none", "can"}));
  std::string sumo_backend_override, sumo_binary_override, summary_path, can_override;
  app.add_option("--can-bus", can_override,
                 "vehicle CAN bus URI (overrides twin.can_bus): auto, socketcan:<if>, udp:...");
  app.add_option("--sumo-backend", sumo_backend_override, "libsumo|libtraci (overrides twin.sumo.backend)")
      ->check(CLI::IsMember({"libsumo", "libtraci"}));
  app.add_option("--sumo-binary", sumo_binary_override,
                 "libtraci: start this SUMO binary, e.g. sumo-gui (overrides twin.sumo.binary)");
  app.add_option("--summary", summary_path, "write the run's SUMO summary (collisions, ego trip) as JSON here");
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil-twin", cli.log_level);

  TwinConfig config;
  auto options = vil::node::load_process_config(
      cli, "vil-twin", "twin", [&](vil::config::ConfigReader& twin) { config = read_twin_config(twin); });
  if (!options) {
    return vil::node::refuse_to_start(options.error());
  }
  if (!scenario_override.empty()) {
    config.scenario = vil::config::resolve_config_path(scenario_override, VIL_DEPLOY_DIR);
  }
  if (!vehicle_link_override.empty()) {
    config.vehicle_link = vehicle_link_override;
  }
  if (!can_override.empty()) {
    config.can_bus = can_override;
  }
  if (!sumo_backend_override.empty()) {
    config.sumo.backend = sumo_backend_override;
  }
  if (!sumo_binary_override.empty()) {
    config.sumo.binary = sumo_binary_override;
  }
  config.summary_path = summary_path;
  if (seed_override >= 0) {
    config.seed = static_cast<std::uint64_t>(seed_override);
  }
  if (demand_scale_override >= 0.0) {
    config.demand_scale = demand_scale_override;
  }
  auto scenario_file = vil::config::ConfigReader::from_file(config.scenario);
  if (!scenario_file) {
    return vil::node::refuse_to_start(scenario_file.error());
  }
  vil::twin::Scenario scenario = vil::twin::read_scenario(scenario_file.value());
  if (auto ok = scenario_file.value().finish(); !ok) {
    return vil::node::refuse_to_start(ok.error());
  }
  if (auto ok = vil::twin::check_sumo_inputs(scenario, kScenarioDir, VIL_SCENARIO_BUILD_DIR); !ok) {
    return vil::node::refuse_to_start({config.scenario + ": " + ok.error().message});
  }
  if (options.value().check_config_only) {
    if (auto ok = check_route(config, scenario); !ok) {
      return vil::node::refuse_to_start({config.scenario + ": " + ok.error().message});
    }
  }
  options.value().time_master = true;
  options.value().step_s = config.lockstep_step_s;

  spdlog::info("scenario '{}' seed {} demand scale {}", config.scenario, config.seed, config.demand_scale);
  return vil::node::run_node<TwinNode>(options.value(), config, std::move(scenario));
}
