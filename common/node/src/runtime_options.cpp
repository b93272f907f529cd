#include <atomic>
#include <csignal>

#include "vil/node/node_runtime.hpp"

namespace vil::node {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int /*signal*/) {
  g_stop.store(true);
}

}  // namespace

void install_stop_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stop_requested() {
  return g_stop.load();
}

void request_stop() {
  g_stop.store(true);
}

std::optional<TimeMode> parse_time_mode(const std::string& text) {
  if (text == "realtime") {
    return TimeMode::kRealtime;
  }
  if (text == "lockstep") {
    return TimeMode::kLockstep;
  }
  return std::nullopt;
}

const char* to_string(TimeMode mode) {
  return mode == TimeMode::kRealtime ? "realtime" : "lockstep";
}

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    out += (out.empty() ? "" : ",") + n;
  }
  return out;
}

void read_runtime_section(config::ConfigReader& runtime, RuntimeOptions& options) {
  options.heartbeat_rate_hz = runtime.number("heartbeat_rate_hz", 0.1, 100.0);
  options.heartbeat_phase_s = runtime.number("heartbeat_phase_s", 0.0, 0.999 / options.heartbeat_rate_hz);
  options.lockstep_timeout_s = runtime.number("lockstep_timeout_s", 0.1, 600.0);
  options.discovery_timeout_s = runtime.number("discovery_timeout_s", 0.1, 600.0);
  const std::string qos = runtime.text("qos_file");
  options.qos_file = qos.empty() || qos.front() == '/' ? qos : std::string(VIL_DEPLOY_DIR) + "/" + qos;
  options.realtime = read_realtime_section(runtime);
  options.transport = runtime.choice("transport", {"default", "shm", "udp"});
  options.period_grid_s = runtime.number("period_grid_s", 0.0, 10.0);
}

}  // namespace vil::node
