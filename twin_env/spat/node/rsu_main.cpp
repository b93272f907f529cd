// vil-rsu: the roadside unit stand-in. Broadcasts J2735 SPaT (10 Hz) and MAP
// (1 Hz) over UDP from the fixed-time signal plan of the actual lights,
// stamped with UTC as a real unit does. No DDS: it is not part of the vehicle.
#include <CLI/CLI.hpp>
#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include "udp_socket.hpp"
#include "vil/config/parameter_table.hpp"
#include "vil/core/clock.hpp"
#include "vil/j2735/ieee1609.hpp"
#include "vil/j2735/j2735.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_cli.hpp"
#include "vil/spat/rsu.hpp"

namespace {

struct RsuConfig {
  std::string signal_plan;
  std::vector<std::string> lights;
  std::string destination;
  double spat_rate_hz{};
  double map_rate_hz{};
  bool ieee1609_wrap{};
};

std::string deploy_path(const std::string& p) {
  return p.empty() || p.front() == '/' ? p : std::string(VIL_DEPLOY_DIR) + "/" + p;
}

// print_parameters: prints the file's parameter table (--print-parameters).
vil::core::Result<RsuConfig> load_config(const std::string& path, bool print_parameters) {
  auto file = vil::config::ConfigReader::from_file(path);
  if (!file) {
    return file.error();
  }
  auto rsu = file.value().section("rsu");
  RsuConfig c;
  c.signal_plan = deploy_path(rsu.text("signal_plan"));
  c.lights = rsu.text_list("lights");
  c.destination = rsu.text("destination");
  c.spat_rate_hz = rsu.number("spat_rate_hz", 0.1, 100.0);
  c.map_rate_hz = rsu.number("map_rate_hz", 0.0, 10.0);
  c.ieee1609_wrap = rsu.flag("ieee1609_wrap");
  if (auto ok = file.value().finish(); !ok) {
    return ok.error();
  }
  if (print_parameters) {
    vil::config::print_parameter_table(file.value(), path);
  }
  return c;
}

vil::core::Result<std::vector<const vil::spat::PlannedIntersection*>> select_lights(
    const vil::spat::SignalPlan& plan, const std::vector<std::string>& ids) {
  std::vector<const vil::spat::PlannedIntersection*> out;
  for (const auto& x : plan.intersections) {
    if (ids.empty()) {
      out.push_back(&x);
    }
  }
  for (const auto& id : ids) {
    const auto* x = plan.find(id);
    if (x == nullptr) {
      return vil::core::make_error("rsu.lights: '" + id + "' is not a light of the signal plan");
    }
    out.push_back(x);
  }
  return out;
}

struct RsuCli {
  std::string config_path = std::string(VIL_DEPLOY_DIR) + "/config/rsu.yaml";
  std::string destination, plan_path, log_level = "info";
  std::vector<std::string> lights;
  double duration_s = 0.0, shift_s = 0.0;
  bool wrap = false, check_config = false, print_parameters = false;
};

// What the unit broadcasts, validated: the configuration with the command
// line's overrides, the signal plan, the selected lights and the socket.
struct Rsu {
  RsuConfig config;
  vil::spat::SignalPlan plan;
  std::vector<const vil::spat::PlannedIntersection*> lights;
  std::optional<vil::spat::UdpSocket> socket;
};

vil::core::Result<std::unique_ptr<Rsu>> load_rsu(const RsuCli& cli) {
  auto config = load_config(cli.config_path, cli.print_parameters);
  if (!config) {
    return config.error();
  }
  auto rsu = std::make_unique<Rsu>();
  auto& c = rsu->config = config.value();
  c.destination = cli.destination.empty() ? c.destination : cli.destination;
  c.signal_plan = cli.plan_path.empty() ? c.signal_plan : cli.plan_path;
  c.lights = cli.lights.empty() ? c.lights : cli.lights;
  c.ieee1609_wrap = c.ieee1609_wrap || cli.wrap;
  auto plan_file = vil::config::ConfigReader::from_file(c.signal_plan);
  if (!plan_file) {
    return plan_file.error();
  }
  rsu->plan = vil::spat::read_signal_plan(plan_file.value());
  for (auto& x : rsu->plan.intersections) {
    x.offset_s += cli.shift_s;
  }
  if (auto ok = plan_file.value().finish(); !ok) {
    return ok.error();
  }
  if (auto ok = vil::spat::check_signal_plan(rsu->plan); !ok) {
    return ok.error();
  }
  auto selected = select_lights(rsu->plan, c.lights);
  if (!selected) {
    return selected.error();
  }
  rsu->lights = selected.value();
  auto socket = vil::spat::UdpSocket::sender_to(c.destination);
  if (!socket) {
    return socket.error();
  }
  rsu->socket.emplace(std::move(socket.value()));
  return rsu;
}

void broadcast(Rsu& rsu, double duration_s) {
  const auto& c = rsu.config;
  const vil::core::UtcClock utc;
  const vil::core::SteadyClock steady;
  const auto period_ns = static_cast<std::int64_t>(1e9 / c.spat_rate_hz);
  const std::int64_t map_every =
      c.map_rate_hz > 0.0 ? std::max<std::int64_t>(1, std::llround(c.spat_rate_hz / c.map_rate_hz)) : 0;
  const std::int64_t start_ns = steady.now_ns();
  std::uint64_t sent_spat = 0, sent_map = 0, send_errors = 0;
  spdlog::info("broadcasting SPaT of {} light(s) at {} Hz to {}{}", rsu.lights.size(), c.spat_rate_hz, c.destination,
               c.ieee1609_wrap ? " (IEEE 1609.2 wrapped)" : "");
  const auto send = [&](vil::core::Result<std::vector<std::uint8_t>> frame, std::uint64_t& sent) {
    if (!frame) {
      spdlog::error("encoding: {}", frame.error().message);
      ++send_errors;
      return;
    }
    if (auto ok = rsu.socket->send(c.ieee1609_wrap ? vil::j2735::wrap_in_unsecured_data(frame.value()) : frame.value());
        !ok) {
      ++send_errors;
      spdlog::warn("{}", ok.error().message);
      return;
    }
    ++sent;
  };
  for (std::int64_t k = 0; !vil::node::stop_requested(); ++k) {
    const std::int64_t due = start_ns + k * period_ns;
    if (duration_s > 0.0 && vil::core::ns_to_s(due - start_ns) >= duration_s) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<std::int64_t>(0, due - steady.now_ns())));
    if (map_every > 0 && k % map_every == 0) {
      send(vil::j2735::encode_map_frame(vil::spat::rsu_map(rsu.lights, 1)), sent_map);
    }
    send(vil::j2735::encode_spat_frame(vil::spat::rsu_spat(rsu.lights, utc.now_ns(), 1)), sent_spat);
  }
  spdlog::info("sent {} SPaT and {} MAP messages, {} errors", sent_spat, sent_map, send_errors);
}

}  // namespace

int main(int argc, char** argv) {
  vil::node::install_stop_signal_handlers();
  CLI::App app{"vil-rsu: roadside unit stand-in broadcasting J2735 SPaT and MAP over UDP"};
  RsuCli cli;
  app.add_option("--config", cli.config_path, "configuration YAML");
  app.add_flag("--ieee1609-wrap", cli.wrap, "send each MessageFrame inside IEEE 1609.2 unsecuredData");
  app.add_option("--shift-s", cli.shift_s, "delay every light's plan by this many seconds (drills and tests)");
  app.add_option("--destination", cli.destination, "host:port to send to (overrides rsu.destination)");
  app.add_option("--signal-plan", cli.plan_path, "signal plan YAML (overrides rsu.signal_plan)");
  app.add_option("--lights", cli.lights, "SUMO ids of the lights to broadcast (overrides rsu.lights)")->delimiter(',');
  app.add_option("--duration-s", cli.duration_s, "stop after this many seconds (0: until SIGINT/SIGTERM)");
  app.add_option("--log-level", cli.log_level, "trace|debug|info|warn|error");
  app.add_flag("--check-config", cli.check_config,
               "validate the configuration, the signal plan, the lights and the destination, and exit without "
               "sending: 0 valid, 2 refused");
  app.add_flag("--print-parameters", cli.print_parameters,
               "print the configuration's parameters (key, unit, range, value, meaning) as a Markdown table and exit");
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil-rsu", cli.log_level);
  auto rsu = load_rsu(cli);
  if (!rsu) {
    return vil::node::refuse_to_start(rsu.error());
  }
  if (cli.print_parameters) return 0;
  if (cli.check_config) {
    spdlog::info("configuration valid (--check-config): nothing sent");
    return 0;
  }
  broadcast(*rsu.value(), cli.duration_s);
  return 0;
}
