#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "vil/node/node_runtime.hpp"

namespace vil::node {

// CLI11's PositiveNumber and NonNegativeNumber spell out their range as 0 to
// 1.8e308 in full when they refuse a value; these name the rule instead.
CLI::Validator positive_number();
CLI::Validator non_negative_number();

// Command-line options every process shares.
struct ProcessCli {
  std::string config_path;
  int domain_id = 0;
  std::string mode = "realtime";
  std::vector<std::string> peers;
  double duration_s = 0.0;
  std::string log_level = "info";
  std::string transport;  // empty: runtime.transport of the YAML file (default: "default")
  int dds_drop_percent = 0;
  std::string metrics_path;
  std::string security_dir;
  int sched_fifo_priority = 0;    // 1..99: overrides runtime.realtime's scheduler and priority
  bool check_config = false;      // validate the configuration and exit (check_config_exit)
  bool print_parameters = false;  // print the configuration's parameter table (Markdown) and exit
};

// Adds the options every process takes: --config, --domain, --mode, --peers, --duration-s, --transport,
// --dds-drop-percent, --metrics, --secure, --sched-fifo, --log-level, --check-config and --print-parameters.
// default_config is relative to deploy/.
void add_process_options(CLI::App& app, ProcessCli& cli, const std::string& default_config);

// Turns the parsed command line into runtime options (process, domain, mode,
// the processes of the run); the YAML `runtime` section fills the rest.
RuntimeOptions runtime_options_from_cli(const ProcessCli& cli, const std::string& process);

// Loads the process's YAML file: the `runtime` section into the returned
// options, the process's own section through read_section; unknown keys and
// bad values make it fail with every problem named. With --print-parameters
// it prints the file's parameter table to stdout (config::parameter_table_markdown),
// and run_node then exits 0.
core::Result<RuntimeOptions> load_process_config(const ProcessCli& cli, const std::string& process,
                                                 const std::string& section,
                                                 const std::function<void(config::ConfigReader&)>& read_section);

// Logs the error and returns the exit code for "refused to start".
int refuse_to_start(const core::Error& error);

// --check-config, once the process has read and validated everything of its
// own: checks what its runtime would refuse before the network
// (NodeRuntime::check), logs the verdict and returns the exit code (0, or
// kExitRefusedToStart).
int check_config_exit(const RuntimeOptions& options);

// The common tail of every process's main(): create the runtime, wire the
// node (constructed from the runtime and `args`), run until stopped.
template <class Node, class... Args>
int run_node(const RuntimeOptions& options, Args&&... args) {
  if (options.print_parameters_only) {
    return 0;
  }
  if (options.check_config_only) {
    return check_config_exit(options);
  }
  install_stop_signal_handlers();
  auto runtime = NodeRuntime::create(options);
  if (!runtime) {
    return refuse_to_start(runtime.error());
  }
  Node node(*runtime.value(), std::forward<Args>(args)...);
  if (auto wired = node.wire(); !wired) {
    // Asked to stop while still wiring (a long start-up): a clean exit, not a refusal.
    return stop_requested() ? 0 : refuse_to_start(wired.error());
  }
  return runtime.value()->run();
}

// The CAN bus URI of a process: `auto` means CAN over UDP on loopback with
// ports derived from the DDS domain (twin and actuator unit on one host; the
// twin's side listens on base + 2 * domain, the actuator's on the next port),
// anything else is used as given (socketcan:can0, udp:...).
std::string resolve_can_uri(const std::string& configured, int domain_id, bool vehicle_side);

// The processes of a default run, used when --peers is not given.
std::vector<std::string> default_run_processes();

}  // namespace vil::node
