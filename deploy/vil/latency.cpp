#include "latency.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "security_cost.hpp"
#include "supervisor.hpp"
#include "three_computers.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_runtime.hpp"

namespace vil::front {
namespace {

using three_computers::shell;
constexpr int kActuatorLoopUs = 10'000;  // deploy/config/actuator.yaml: loop_rate_hz 100
constexpr const char* kCyclictest = "/usr/bin/cyclictest";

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
    const auto specs = stack_specs();
    if (!configurations_valid(specs, "latency")) return node::kExitRefusedToStart;
    if (!run_stack(specs)) return 1;
    return report();
  }

 private:
  ChildSpec spec_of(const std::string& process, std::vector<std::string> args, const std::string& tag) const {
    return {process,
            std::move(args),
            a_.dir + "/" + tag + ".log",
            a_.three_computers ? three_computers::host_of(tag) : "",
            {},
            {}};
  }

  bool start(const ChildSpec& spec) {
    if (sup_.start(spec)) return true;
    spdlog::error("latency: cannot start {}", spec.name);
    return false;
  }
  bool start(const std::string& process, std::vector<std::string> args, const std::string& tag) {
    return start(spec_of(process, std::move(args), tag));
  }

  // Waits, returning early when a process of the stack exits (the baselines may end first).
  void wait_for(double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until && !node::stop_requested()) {
      if (poll()) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  // Reaps the children that exited; true once a process of the stack has.
  bool poll() {
    if (sup_.poll() && stack_exited() && stack_exit_at_ == std::chrono::steady_clock::time_point{}) {
      stack_exit_at_ = std::chrono::steady_clock::now();
    }
    return stack_exited();
  }

  static bool is_baseline(const Child& c) {
    return c.spec.name.rfind("vil-dds-", 0) == 0 || c.spec.name == kCyclictest;
  }

  const Child* first_stack_exit() const {
    for (const auto& c : sup_.children()) {
      if (c.exited && !is_baseline(c)) return &c;
    }
    return nullptr;
  }
  bool stack_exited() const { return first_stack_exit() != nullptr; }

  // A process of the stack that ends before the run leaves the rest measuring
  // a stack without it: a report of that would be wrong, so none is written.
  bool ended_early() const {
    const Child* c = first_stack_exit();
    if (c == nullptr) return false;
    const double after_s = std::chrono::duration<double>(stack_exit_at_ - stack_started_).count();
    spdlog::error(
        "latency: {} ended after {:.0f} s of the {} s run ({}; log: {}/{}.log); no report is written. The twin "
        "ends where its scenario's route ends: give a longer route (--scenario) or a shorter --duration-s",
        c->spec.name, after_s, a_.duration_s, c->how, a_.dir, c->spec.name);
    return true;
  }

  std::string transport() const { return a_.three_computers ? "udp" : a_.transport; }

  // The actuator unit, and cyclictest as its loop's baseline, run one
  // priority above the rest (the deployment guide: the actuator unit takes the
  // highest priority), so its loop never waits for a planner or twin thread.
  int priority_of(const std::string& process) const {
    const bool above = process == "vil-actuator" || process == kCyclictest;
    return a_.sched_fifo_priority + (above ? 1 : 0);
  }

  std::vector<std::string> with_sched_fifo(std::vector<std::string> args, const std::string& process) const {
    if (a_.sched_fifo_priority > 0) args.insert(args.end(), {"--sched-fifo", std::to_string(priority_of(process))});
    return args;
  }

  std::vector<ChildSpec> stack_specs() const {
    const std::vector<std::string> common = {"--domain", std::to_string(a_.domain), "--mode", "realtime", "--transport",
                                             transport()};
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
    // The twin runs its SUMO step one priority below (vil-twin's world
    // thread), so that step never holds the planner off a core.
    std::vector<std::string> twin_args = {"--scenario", a_.scenario, "--can-bus", twin_can};
    std::vector<std::string> planner_args, actuator_args = {"--can-bus", actuator_can};
    if (!a_.secure_dir.empty()) {
      for (auto* args : {&twin_args, &planner_args, &actuator_args})
        args->insert(args->end(), {"--secure", a_.secure_dir});
    }
    return {
        spec_of("vil-twin", with("vil-twin", with_sched_fifo(twin_args, "vil-twin")), "vil-twin"),
        spec_of("vil-planner", with("vil-planner", with_sched_fifo(planner_args, "vil-planner")), "vil-planner"),
        spec_of("vil-actuator", with("vil-actuator", with_sched_fifo(actuator_args, "vil-actuator")), "vil-actuator")};
  }

  bool run_stack(const std::vector<ChildSpec>& specs) {
    stack_started_ = std::chrono::steady_clock::now();
    for (const auto& spec : specs) {
      if (!start(spec)) return false;
    }
    spdlog::info("latency: the stack runs {} s in real time ({}{}{})", a_.duration_s, transport(),
                 a_.three_computers ? ", three computers" : ", one host",
                 a_.secure_dir.empty() ? "" : ", DDS Security");
    // The baselines run beside the stack, once it is up, so that they see the same load.
    const double settle_s = std::min(5.0, 0.2 * a_.duration_s);
    const double rest_s = a_.duration_s - settle_s;
    const double baseline_s = a_.baseline_s > 0.0 ? std::min(a_.baseline_s, rest_s) : rest_s;
    wait_for(settle_s);
    if (stack_exited() || !start_pingpong(baseline_s) || !start_cyclictest(baseline_s)) return stop_stack();
    wait_for(a_.duration_s - settle_s);
    wait_for_cyclictest();
    return stop_stack();
  }

  bool stop_stack() {
    const bool early = ended_early();
    sup_.stop_all(3.0);
    bool ok = !early;
    for (const auto& c : sup_.children()) {
      if (c.spec.name == kCyclictest) {
        if (c.exit_code != 0) spdlog::warn("latency: cyclictest {}: the report goes without that baseline", c.how);
      } else if (c.exit_code != 0) {
        spdlog::error("latency: {} {} (log: {}/{}.log)", c.spec.name, c.how, a_.dir, c.spec.name);
        ok = false;
      }
    }
    return ok;
  }

  bool start_pingpong_role(const std::string& role, double duration_s, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {role,
                                     "--domain",
                                     std::to_string(a_.domain + 1),
                                     "--transport",
                                     transport(),
                                     "--duration-s",
                                     std::to_string(duration_s),
                                     "--metrics",
                                     a_.dir + "/vil-dds-" + role + ".json"};
    args.insert(args.end(), extra.begin(), extra.end());
    return start("vil-dds-pingpong", with_sched_fifo(std::move(args), "vil-dds-pingpong"), "vil-dds-" + role);
  }

  // The ping's heartbeat has two readers, as each stack process's has. A
  // writer serves the reader that started last first, so the listener starts
  // before the pong, as the twin before the planner and the actuator unit.
  bool start_pingpong(double baseline_s) {
    spdlog::info("latency: raw Fast DDS ping-pong beside the stack, {} s", baseline_s);
    return start_pingpong_role("listener", baseline_s + 5) && start_pingpong_role("pong", baseline_s + 5) &&
           start_pingpong_role("ping", baseline_s, {"--heartbeat-readers", "2"});
  }

  bool start_cyclictest(double baseline_s) {
    spdlog::info("latency: cyclictest at the actuator loop's period ({} us) beside the stack, {} s", kActuatorLoopUs,
                 baseline_s);
    // -v: every cycle's latency, for its period jitter (deploy/tools/latency_report.py).
    std::vector<std::string> args = {"-q", "-v", "-t1"};
    if (a_.sched_fifo_priority > 0) args.insert(args.end(), {"-p", std::to_string(priority_of(kCyclictest))});
    args.insert(args.end(), {"-i", std::to_string(kActuatorLoopUs), "-D", std::to_string(static_cast<int>(baseline_s)),
                             "-h", "100000", "--json=" + a_.dir + "/cyclictest.json"});
    ChildSpec s{kCyclictest,
                std::move(args),
                a_.dir + "/cyclictest.log",
                a_.three_computers ? three_computers::host_of("vil-actuator") : "",
                {},
                {}};
    if (sup_.start(s)) return true;
    spdlog::error("latency: cannot start {}", kCyclictest);
    return false;
  }

  // Its -D counts whole seconds from its own start, so it may end a moment
  // after the stack's run; it writes its histogram only when it ends by itself.
  void wait_for_cyclictest() {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    const auto running = [this] {
      return std::any_of(sup_.children().begin(), sup_.children().end(),
                         [](const Child& c) { return c.spec.name == kCyclictest && !c.exited; });
    };
    while (!poll() && running() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  int report() {
    const std::string json = a_.json.empty() ? a_.dir + "/latency.json" : a_.json;
    const std::string png = a_.png.empty() ? a_.dir + "/latency.png" : a_.png;
    return shell("/usr/bin/python3 " + std::string(VIL_DEPLOY_DIR) + "/tools/latency_report.py " + a_.dir + " --json " +
                 json + " --png " + png + " --setup '" +
                 (a_.three_computers ? "three computers (network namespaces), UDP" : "one host, " + a_.transport) +
                 (a_.sched_fifo_priority > 0
                      ? ", SCHED_FIFO " + std::to_string(a_.sched_fifo_priority) + " (actuator unit and cyclictest " +
                            std::to_string(priority_of(kCyclictest)) + ")"
                      : "") +
                 "'");
  }

  const LatencyArgs& a_;
  Supervisor sup_;
  std::chrono::steady_clock::time_point stack_started_, stack_exit_at_;
};

int run_once(const LatencyArgs& a) {
  std::filesystem::create_directories(a.dir);
  LatencyRun run(a);
  return run.run();
}

// The stack's processes' metrics of one pass, in `dir`.
core::Result<std::vector<artifacts::NodeMetrics>> stack_metrics(const std::string& dir) {
  std::vector<artifacts::NodeMetrics> out;
  for (const char* process : {"vil-twin", "vil-planner", "vil-actuator"}) {
    auto m = artifacts::read_node_metrics(dir + "/" + process + ".json");
    if (!m) return m.error();
    out.push_back(std::move(m.value()));
  }
  return out;
}

int measure_security_cost(const LatencyArgs& a) {
  LatencyArgs plain = a;
  plain.secure_dir.clear();
  plain.dir = a.dir + "/plain";
  LatencyArgs secure = a;
  secure.dir = a.dir + "/secure";
  spdlog::info("latency: the stack unsecured ({}), then with DDS Security ({})", plain.dir, secure.dir);
  if (const int code = run_once(plain); code != 0) return code;
  if (const int code = run_once(secure); code != 0) return code;
  auto plain_metrics = stack_metrics(plain.dir);
  auto secure_metrics = stack_metrics(secure.dir);
  if (!plain_metrics || !secure_metrics) {
    spdlog::error("latency: {}", (!plain_metrics ? plain_metrics : secure_metrics).error().message);
    return 1;
  }
  SecurityCost cost = security_cost(plain_metrics.value(), secure_metrics.value());
  cost.plain_dir = plain.dir;
  cost.secure_dir = secure.dir;
  const std::string path = a.dir + "/security_cost.json";
  if (auto ok = write_security_cost(path, cost); !ok) {
    spdlog::error("latency: {}", ok.error().message);
    return 1;
  }
  std::printf("What DDS Security costs, per topic (the same stack, unsecured and secured; %s):\n%s", path.c_str(),
              security_cost_table(cost).c_str());
  return 0;
}

}  // namespace

int cmd_latency(const LatencyArgs& args) {
  LatencyArgs a = args;
  if (a.dir.empty()) {
    char tmpl[] = "/tmp/vil-latency-XXXXXX";
    a.dir = mkdtemp(tmpl) != nullptr ? tmpl : "/tmp";
  }
  return a.secure_dir.empty() ? run_once(a) : measure_security_cost(a);
}

}  // namespace vil::front
