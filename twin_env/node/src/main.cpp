// vil-twin: the virtual environment (paper Sec. V-B) and, in lockstep mode, the time master.
#include <algorithm>
#include <cmath>
#include <memory>

#include "localization.h"
#include "spat.h"
#include "vil/log/log.hpp"
#include "vil/node/node_cli.hpp"
#include "vil/twin/corridor_world.hpp"
#include "vil/twin/vehicle_can_link.hpp"
#include "world.h"

namespace {

using vil::node::NodeRuntime;

struct TwinConfig {
  std::string scenario_path;
  std::uint64_t seed = 1;
  double lockstep_step_s = 0.01;
  double world_rate_hz = 10.0;
  double spat_rate_hz = 10.0;
  double vehicle_range_m = 150.0;
  std::string vehicle_link;  // "none": placeholder ego at constant speed; "can": virtual vehicle on CAN
  std::string can_bus;
  double vehicle_rate_hz = 100.0;
};

TwinConfig read_twin_config(vil::config::ConfigReader& twin) {
  TwinConfig c;
  const std::string scenario = twin.text("scenario");
  c.scenario_path =
      scenario.empty() || scenario.front() == '/' ? scenario : std::string(VIL_DEPLOY_DIR) + "/" + scenario;
  c.seed = static_cast<std::uint64_t>(twin.integer("seed", 0, INT32_MAX));
  c.lockstep_step_s = twin.number("lockstep_step_s", 0.001, 0.1);
  c.world_rate_hz = twin.number("world_rate_hz", 1.0, 1000.0);
  c.spat_rate_hz = twin.number("spat_rate_hz", 0.5, 100.0);
  c.vehicle_range_m = twin.number("vehicle_range_m", 10.0, 2000.0);
  c.vehicle_link = twin.choice("vehicle_link", {"none", "can"});
  c.can_bus = twin.text("can_bus");
  c.vehicle_rate_hz = twin.number("vehicle_rate_hz", 10.0, 1000.0);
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

// Wires the corridor world to DDS: localization and world at the world rate, SPaT at its rate.
class TwinNode {
 public:
  TwinNode(NodeRuntime& runtime, const TwinConfig& config, vil::twin::Scenario scenario)
      : runtime_(runtime), config_(config), world_(std::move(scenario), config.seed) {}

  vil::core::Status wire() {
    auto& p = runtime_.participant();
    auto loc = p.writer<vil::msg::Localization>(vil::dds::topic::kLocalization);
    auto world = p.writer<vil::msg::WorldVehicles>(vil::dds::topic::kWorldVehicles);
    auto spat = p.writer<vil::msg::Spat>(vil::dds::topic::kSpat);
    if (!loc || !world || !spat) {
      return vil::core::make_error(!loc ? loc.error().message : !world ? world.error().message : spat.error().message);
    }
    localization_writer_ = loc.value();
    world_writer_ = world.value();
    spat_writer_ = spat.value();
    near_.reserve(world_.traffic().size());
    if (config_.vehicle_link == "can") {
      const auto uri = vil::node::resolve_can_uri(config_.can_bus, runtime_.options().domain_id, true);
      auto bus = vil::can::open_can_bus(uri);
      if (!bus) {
        return bus.error();
      }
      channel_ = std::make_unique<vil::node::CanChannel>("vehicle", std::move(bus.value()));
      runtime_.add_can_channel(channel_.get());
      vil::twin::VehicleTruth start;
      start.x_m = world_.scenario().ego_start_s_m;
      start.y_m = (world_.scenario().ego_lane + 0.5) * world_.scenario().lane_width_m;
      start.speed_mps = world_.scenario().ego_speed_mps;
      link_.reset(start);
      received_.reserve(64);
      to_send_.reserve(8);
      runtime_.add_periodic("vehicle", config_.vehicle_rate_hz, [this](std::int64_t now) { step_vehicle(now); });
      spdlog::info("virtual vehicle on CAN bus {}", uri);
    }
    spat_.signals().resize(world_.scenario().signals.size());
    runtime_.add_periodic("world", config_.world_rate_hz, [this](std::int64_t now) { step_world(now); });
    runtime_.add_periodic("spat", config_.spat_rate_hz, [this](std::int64_t now) { publish_spat(now); });
    return vil::core::Ok{};
  }

 private:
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
    const double w = world_.scenario().lane_width_m;
    const int lane = std::clamp(static_cast<int>(std::floor(truth.y_m / w)), 0, world_.scenario().lane_count - 1);
    world_.set_ego(truth.x_m, lane, truth.speed_mps);
  }

  void step_world(std::int64_t now_ns) {
    const double t_s = vil::core::ns_to_s(now_ns);
    if (started_) {
      world_.step(t_s - last_step_s_);
    }
    started_ = true;
    last_step_s_ = t_s;
    const auto& ego = world_.ego();
    const double lane_width = world_.scenario().lane_width_m;
    localization_.x_m(ego.s_m);
    localization_.y_m((ego.lane_index + 0.5) * lane_width);
    localization_.heading_rad(0.0);
    localization_.speed_mps(ego.speed_mps);
    if (channel_) {
      const auto& truth = link_.truth();
      localization_.y_m(truth.y_m);
      localization_.heading_rad(truth.heading_rad);
      localization_.e_y_m(truth.y_m - (ego.lane_index + 0.5) * lane_width);
      localization_.e_psi_rad(truth.heading_rad);
      localization_.accel_mps2(truth.accel_mps2);
      localization_.yaw_rate_radps(truth.yaw_rate_radps);
    }
    localization_.s_m(ego.s_m);
    localization_.lane_index(ego.lane_index);
    localization_writer_->publish(localization_);

    world_.vehicles_near_ego(config_.vehicle_range_m, near_);
    auto& out = world_msg_.vehicles();
    out.resize(near_.size());
    for (std::size_t i = 0; i < near_.size(); ++i) {
      const auto& v = *near_[i];
      out[i].id(v.id);
      out[i].lane_index(v.lane_index);
      out[i].s_m(v.s_m);
      out[i].speed_mps(v.speed_mps);
      out[i].length_m(v.length_m);
      out[i].width_m(v.width_m);
      out[i].x_m(v.s_m);
      out[i].y_m((v.lane_index + 0.5) * lane_width);
    }
    world_writer_->publish(world_msg_);
  }

  void publish_spat(std::int64_t now_ns) {
    const auto& signals = world_.scenario().signals;
    for (std::size_t i = 0; i < signals.size(); ++i) {
      const auto timing = vil::twin::signal_timing_at(signals[i], vil::core::ns_to_s(now_ns));
      auto& s = spat_.signals()[i];
      s.intersection_id(signals[i].intersection_id);
      s.signal_group(signals[i].signal_group);
      s.stop_line_s_m(signals[i].stop_line_s_m);
      s.lane_indices(signals[i].lane_indices);
      s.available(true);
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

  NodeRuntime& runtime_;
  TwinConfig config_;
  vil::twin::CorridorWorld world_;
  vil::twin::VehicleCanLink link_{vil::twin::VehicleParams{}, vil::twin::VehicleLinkParams{}};
  std::unique_ptr<vil::node::CanChannel> channel_;
  std::vector<vil::can::CanFrame> received_, to_send_;
  std::uint64_t vehicle_steps_ = 0;
  bool started_ = false;
  double last_step_s_ = 0.0;
  std::vector<const vil::twin::VehicleState*> near_;
  vil::dds::Writer<vil::msg::Localization>* localization_writer_ = nullptr;
  vil::dds::Writer<vil::msg::WorldVehicles>* world_writer_ = nullptr;
  vil::dds::Writer<vil::msg::Spat>* spat_writer_ = nullptr;
  vil::msg::Localization localization_;
  vil::msg::WorldVehicles world_msg_;
  vil::msg::Spat spat_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vil-twin: digital twin (world, traffic, signals, SPaT) and lockstep time master"};
  vil::node::ProcessCli cli;
  vil::node::add_process_options(app, cli, "config/twin.yaml");
  std::string scenario_override;
  std::int64_t seed_override = -1;
  app.add_option("--scenario", scenario_override, "scenario YAML (overrides twin.scenario)");
  app.add_option("--seed", seed_override, "traffic seed (overrides twin.seed)")->check(CLI::NonNegativeNumber);
  std::string vehicle_link_override;
  app.add_option("--vehicle-link", vehicle_link_override, "none|can (overrides twin.vehicle_link)")
      ->check(CLI::IsMember({"none", "can"}));
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil-twin", cli.log_level);

  TwinConfig config;
  auto options = vil::node::load_process_config(
      cli, "vil-twin", "twin", [&](vil::config::ConfigReader& twin) { config = read_twin_config(twin); });
  if (!options) {
    return vil::node::refuse_to_start(options.error());
  }
  if (!scenario_override.empty()) {
    config.scenario_path = scenario_override;
  }
  if (!vehicle_link_override.empty()) {
    config.vehicle_link = vehicle_link_override;
  }
  if (seed_override >= 0) {
    config.seed = static_cast<std::uint64_t>(seed_override);
  }
  auto scenario_file = vil::config::ConfigReader::from_file(config.scenario_path);
  if (!scenario_file) {
    return vil::node::refuse_to_start(scenario_file.error());
  }
  vil::twin::Scenario scenario = vil::twin::read_scenario(scenario_file.value());
  if (auto ok = scenario_file.value().finish(); !ok) {
    return vil::node::refuse_to_start(ok.error());
  }
  options.value().time_master = true;
  options.value().step_s = config.lockstep_step_s;

  spdlog::info("scenario '{}' seed {}", config.scenario_path, config.seed);
  return vil::node::run_node<TwinNode>(options.value(), config, std::move(scenario));
}
