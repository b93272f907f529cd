#include "latency.hpp"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "supervisor.hpp"
#include "three_computers.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_runtime.hpp"

namespace vil::front {
namespace {

using three_computers::shell;
constexpr int kActuatorLoopUs = 10'000;  // deploy/config/actuator.yaml: loop_rate_hz 100

class LatencyRun {
 public:
  explicit LatencyRun(const LatencyArgs& a) : a_(a), sup_(executable_dir()) {}
  ~LatencyRun() {
    sup_.stop_all(2.0);
    if (a_.three_computers) three_computers::network_down();
  }

  int run() {
    if (a_.three_computers && !three_computers::network_up()) {
      spdlog::error("latency: {} up failed", three_computers::kScript);
      return 2;
    }
    if (!run_stack() || !run_pingpong()) return 1;
    run_cyclictest();
    return report();
  }

 private:
  bool start(const std::string& process, std::vector<std::string> args, const std::string& tag) {
    ChildSpec s{process,
                std::move(args),
                a_.dir + "/" + tag + ".log",
                a_.three_computers ? three_computers::host_of(tag) : "",
                {}};
    if (sup_.start(s)) return true;
    spdlog::error("latency: cannot start {}", process);
    return false;
  }

  void wait_for(double seconds, bool stop_when_one_exits) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until && !node::stop_requested()) {
      if (sup_.poll() && stop_when_one_exits) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  bool run_stack() {
    const std::string transport = a_.three_computers ? "udp" : a_.transport;
    const std::vector<std::string> common = {"--domain", std::to_string(a_.domain), "--mode", "realtime", "--transport",
                                             transport};
    std::string twin_can = "auto", actuator_can = "auto";
    if (a_.three_computers) {
      twin_can = three_computers::kTwinCan;
      actuator_can = three_computers::kActuatorCan;
    }
    const auto with = [&](const std::string& p, std::vector<std::string> extra) {
      extra.insert(extra.begin(), common.begin(), common.end());
      extra.insert(extra.end(), {"--metrics", a_.dir + "/" + p + ".json"});
      return extra;
    };
    if (!start("vil-twin", with("vil-twin", {"--scenario", "scenarios/short.yaml", "--can-bus", twin_can}),
               "vil-twin") ||
        !start("vil-planner", with("vil-planner", {}), "vil-planner") ||
        !start("vil-actuator", with("vil-actuator", {"--can-bus", actuator_can}), "vil-actuator")) {
      return false;
    }
    spdlog::info("latency: the stack runs {} s in real time ({}{})", a_.duration_s, transport,
                 a_.three_computers ? ", three computers" : ", one host");
    wait_for(a_.duration_s, true);
    sup_.stop_all(3.0);
    for (const auto& c : sup_.children()) {
      if (c.exit_code != 0) {
        spdlog::error("latency: {} {} (log: {}/{}.log)", c.spec.name, c.how, a_.dir, c.spec.name);
        return false;
      }
    }
    return true;
  }

  bool run_pingpong() {
    const std::string transport = a_.three_computers ? "udp" : a_.transport;
    const std::string d = std::to_string(a_.domain + 1);
    const std::string s = std::to_string(a_.baseline_s);
    spdlog::info("latency: raw Fast DDS ping-pong, {} s", a_.baseline_s);
    if (!start("vil-dds-pingpong",
               {"pong", "--domain", d, "--transport", transport, "--duration-s", std::to_string(a_.baseline_s + 5),
                "--metrics", a_.dir + "/vil-dds-pong.json"},
               "vil-dds-pong") ||
        !start("vil-dds-pingpong",
               {"ping", "--domain", d, "--transport", transport, "--duration-s", s, "--metrics",
                a_.dir + "/vil-dds-ping.json"},
               "vil-dds-ping")) {
      return false;
    }
    wait_for(a_.baseline_s + 10, false);
    sup_.stop_all(2.0);
    return true;
  }

  void run_cyclictest() {
    spdlog::info("latency: cyclictest at the actuator loop's period ({} us), {} s", kActuatorLoopUs, a_.baseline_s);
    const std::string netns = a_.three_computers ? "ip netns exec mabx " : "";
    const int code = shell(netns + "cyclictest -q -t1 -i " + std::to_string(kActuatorLoopUs) + " -D " +
                           std::to_string(static_cast<int>(a_.baseline_s)) + " -h 100000 --json=" + a_.dir +
                           "/cyclictest.json > " + a_.dir + "/cyclictest.log 2>&1");
    if (code != 0) spdlog::warn("latency: cyclictest failed ({}): the report goes without that baseline", code);
  }

  int report() {
    const std::string json = a_.json.empty() ? a_.dir + "/latency.json" : a_.json;
    const std::string png = a_.png.empty() ? a_.dir + "/latency.png" : a_.png;
    return shell("/usr/bin/python3 " + std::string(VIL_DEPLOY_DIR) + "/tools/latency_report.py " + a_.dir + " --json " +
                 json + " --png " + png + " --setup '" +
                 (a_.three_computers ? "three computers (network namespaces), UDP" : "one host, " + a_.transport) +
                 "'");
  }

  const LatencyArgs& a_;
  Supervisor sup_;
};

}  // namespace

int cmd_latency(const LatencyArgs& args) {
  LatencyArgs a = args;
  if (a.dir.empty()) {
    char tmpl[] = "/tmp/vil-latency-XXXXXX";
    a.dir = mkdtemp(tmpl) != nullptr ? tmpl : "/tmp";
  }
  std::filesystem::create_directories(a.dir);
  LatencyRun run(a);
  return run.run();
}

}  // namespace vil::front
