#include "vil/node/node_cli.hpp"

#include <algorithm>

#include "vil/config/parameter_table.hpp"
#include "vil/dds/topics.hpp"
#include "vil/log/log.hpp"

namespace vil::node {

namespace {

// `description` is what --help shows beside the option's type.
CLI::Validator number_above(double floor, bool floor_allowed, const std::string& rule, const std::string& description) {
  return CLI::Validator(
      [floor, floor_allowed, rule](std::string& input) {
        double value = 0.0;
        const bool converted = CLI::detail::lexical_cast(input, value);
        const bool allowed = converted && (value > floor || (floor_allowed && value == floor));
        return allowed ? std::string() : input + " is not " + rule;
      },
      description);
}

}  // namespace

CLI::Validator positive_number() {
  return number_above(0.0, false, "a positive number", "POSITIVE");
}

CLI::Validator non_negative_number() {
  return number_above(0.0, true, "zero or a positive number", "NONNEGATIVE");
}

void add_process_options(CLI::App& app, ProcessCli& cli, const std::string& default_config) {
  cli.config_path = std::string(VIL_DEPLOY_DIR) + "/" + default_config;
  app.add_option("--config", cli.config_path, "YAML configuration file")->capture_default_str();
  app.add_option("--domain", cli.domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--mode", cli.mode, "time mode")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->capture_default_str();
  app.add_option("--peers", cli.peers,
                 "the other processes of this run, comma separated (default: vil-twin,vil-planner,vil-actuator)")
      ->delimiter(',');
  app.add_option("--duration-s", cli.duration_s, "stop after this long (0: until SIGINT/SIGTERM)")
      ->check(non_negative_number())
      ->capture_default_str();
  app.add_option("--transport", cli.transport, "DDS transport: default|shm|udp (overrides runtime.transport)")
      ->check(CLI::IsMember({"default", "shm", "udp"}));
  app.add_option("--dds-drop-percent", cli.dds_drop_percent,
                 "drills only: drop this percentage of the process's outgoing DDS data (Fast DDS test UDPv4 transport)")
      ->check(CLI::Range(0, 100));
  app.add_option("--metrics", cli.metrics_path,
                 "write per-topic latency, loop jitter and chain histograms as JSON here at exit");
  app.add_option("--secure", cli.security_dir,
                 "DDS Security: authenticate, obey the signed permissions and encrypt, with the PKI in this folder "
                 "(deploy/security/make_pki.sh)");
  app.add_option("--sched-fifo", cli.sched_fifo_priority,
                 "run the process's threads SCHED_FIFO at this priority, its DDS threads included (overrides "
                 "runtime.realtime's scheduler and priority)")
      ->check(CLI::Range(1, 99));
  app.add_option("--log-level", cli.log_level, "trace|debug|info|warn|error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  app.add_flag("--check-config", cli.check_config,
               "validate the configuration (and whatever it names: scenario, QoS profiles, DDS Security files) "
               "and exit without starting: 0 valid, 2 refused");
  app.add_flag("--print-parameters", cli.print_parameters,
               "print the configuration's parameters (key, unit, range, value, meaning) as a Markdown table and exit");
}

std::string resolve_can_uri(const std::string& configured, int domain_id, bool vehicle_side) {
  if (configured != "auto") {
    return configured;
  }
  constexpr int kBasePort = 29000;
  const int vehicle_port = kBasePort + 2 * domain_id;
  const int actuator_port = vehicle_port + 1;
  const int local = vehicle_side ? vehicle_port : actuator_port;
  const int peer = vehicle_side ? actuator_port : vehicle_port;
  return "udp:127.0.0.1:" + std::to_string(local) + ",127.0.0.1:" + std::to_string(peer);
}

std::vector<std::string> default_run_processes() {
  return {std::string(dds::process::kTwin), std::string(dds::process::kPlanner), std::string(dds::process::kActuator)};
}

core::Result<RuntimeOptions> load_process_config(const ProcessCli& cli, const std::string& process,
                                                 const std::string& section,
                                                 const std::function<void(config::ConfigReader&)>& read_section) {
  auto file = config::ConfigReader::from_file(cli.config_path);
  if (!file) {
    return file.error();
  }
  RuntimeOptions options = runtime_options_from_cli(cli, process);
  auto runtime = file.value().section("runtime");
  read_runtime_section(runtime, options);
  if (cli.sched_fifo_priority > 0) options.realtime.set_fifo(cli.sched_fifo_priority);
  options.transport = cli.transport.empty() ? options.transport : cli.transport;
  options.dds_drop_percent = cli.dds_drop_percent;
  options.metrics_path = cli.metrics_path;
  options.security_dir = cli.security_dir;
  options.check_config_only = cli.check_config;
  auto own = file.value().section(section);
  read_section(own);
  if (auto ok = file.value().finish(); !ok) {
    return ok.error();
  }
  if (cli.print_parameters) {
    config::print_parameter_table(file.value(), cli.config_path);
    options.print_parameters_only = true;
  }
  return options;
}

int refuse_to_start(const core::Error& error) {
  spdlog::error("{}", error.message);
  return kExitRefusedToStart;
}

int check_config_exit(const RuntimeOptions& options) {
  if (auto ok = NodeRuntime::check(options); !ok) {
    return refuse_to_start(ok.error());
  }
  spdlog::info("configuration valid (--check-config): nothing started");
  return 0;
}

RuntimeOptions runtime_options_from_cli(const ProcessCli& cli, const std::string& process) {
  RuntimeOptions options;
  options.process = process;
  options.domain_id = cli.domain_id;
  options.mode = parse_time_mode(cli.mode).value_or(TimeMode::kRealtime);
  options.duration_s = cli.duration_s;
  options.run_processes = cli.peers.empty() ? default_run_processes() : cli.peers;
  if (std::find(options.run_processes.begin(), options.run_processes.end(), process) == options.run_processes.end()) {
    options.run_processes.push_back(process);
  }
  return options;
}

}  // namespace vil::node
