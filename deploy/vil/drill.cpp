// vil drill: starts the stack in real-time mode, drives to a steady state,
// injects one fault from outside the victim, and judges the response from
// the run's recording (drill_verdict.hpp). The catalogue is drill_catalogue.cpp.
#include "drill.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "actuator.h"
#include "control.h"
#include "fault.h"
#include "health.h"
#include "localization.h"
#include "msg_names.hpp"
#include "operator.h"
#include "recording_decoder.hpp"
#include "spat.h"
#include "supervisor.hpp"
#include "three_computers.hpp"
#include "udp_socket.hpp"
#include "vil/artifacts/json_file.hpp"
#include "vil/artifacts/twin_summary.hpp"
#include "vil/can/can_bus.hpp"
#include "vil/can/can_fault_injector.hpp"
#include "vil/dds/cdr.hpp"
#include "vil/dds/participant.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_runtime.hpp"
#include "vil/recording/recording.hpp"

namespace vil::front {
namespace {

constexpr int kFirstDomain = 180;
constexpr int kCanProxyBasePort = 29800;
constexpr int kIngestBasePort = 48100;
constexpr double kSteadySpeedMps = 5.0;
constexpr double kSteadyHoldS = 2.0;
constexpr double kSteadyTimeoutS = 60.0;
// Between the lanes: in lane keeping the ego stays within centimetres of its lane's centre.
constexpr double kLaneChangeOffsetM = 0.8;
constexpr double kHoldReadyS = 0.5;
constexpr double kRogueMatchTimeoutS = 10.0;
constexpr const char* kLibFaketime = "/usr/lib/x86_64-linux-gnu/faketime/libfaketimeMT.so.1";

// The steady clock, `lag_ns` behind: a rogue publisher's stale stamps.
class LaggingClock final : public core::Clock {
 public:
  LaggingClock(const core::Clock& base, std::int64_t lag_ns) : base_(base), lag_ns_(lag_ns) {}
  std::int64_t now_ns() const override { return base_.now_ns() - lag_ns_; }
  bool is_simulated() const override { return false; }

 private:
  const core::Clock& base_;
  std::int64_t lag_ns_;
};
using three_computers::shell;

// Moves this thread (and the threads it starts later) into a named network
// namespace, and back when it goes out of scope.
class NetnsEntry {
 public:
  explicit NetnsEntry(const std::string& name) {
    original_ = ::open("/proc/self/ns/net", O_RDONLY | O_CLOEXEC);
    const int target = ::open(("/var/run/netns/" + name).c_str(), O_RDONLY | O_CLOEXEC);
    entered_ = original_ >= 0 && target >= 0 && setns(target, CLONE_NEWNET) == 0;
    if (target >= 0) ::close(target);
  }
  ~NetnsEntry() {
    if (entered_) (void)setns(original_, CLONE_NEWNET);
    if (original_ >= 0) ::close(original_);
  }
  bool entered() const { return entered_; }

 private:
  int original_ = -1;
  bool entered_ = false;
};

std::int64_t ns_of(double s) {
  return static_cast<std::int64_t>(s * 1e9);
}

// The injector on the CAN link: two CAN-over-UDP ends (the actuator unit's
// peer and the vehicle's peer) and a thread that forwards frames between
// them through one CanFaultInjector per direction.
class CanLinkInjector {
 public:
  static core::Result<std::unique_ptr<CanLinkInjector>> open(const std::string& actuator_side,
                                                             const std::string& vehicle_side) {
    auto a = can::open_can_bus(actuator_side);
    if (!a) return a.error();
    auto v = can::open_can_bus(vehicle_side);
    if (!v) return v.error();
    std::unique_ptr<CanLinkInjector> self(new CanLinkInjector(std::move(a.value()), std::move(v.value())));
    self->thread_ = std::thread([p = self.get()] { p->run(); });
    return self;
  }
  ~CanLinkInjector() {
    stop_ = true;
    thread_.join();
  }
  void inject(bool to_vehicle, can::CanFault fault, unsigned id, std::int64_t time_ns) {
    pending_id_ = id;
    pending_time_ns_ = time_ns;
    pending_fault_ = static_cast<int>(fault);
    pending_to_vehicle_ = to_vehicle;
    pending_ = true;
  }

 private:
  CanLinkInjector(std::unique_ptr<can::CanBus> a, std::unique_ptr<can::CanBus> v)
      : actuator_side_(std::move(a)), vehicle_side_(std::move(v)) {
    frames_.reserve(64);
  }
  void forward(can::CanBus& from, can::CanBus& to, can::CanFaultInjector& injector) {
    frames_.clear();
    from.receive(frames_, 64, 1'000'000);
    injector.apply(frames_, clock_.now_ns());
    for (const auto& f : frames_) (void)to.send(f);
  }
  void run() {
    while (!stop_) {
      if (pending_.exchange(false)) {
        auto& injector = pending_to_vehicle_ ? to_vehicle_ : to_actuator_;
        injector.set({static_cast<can::CanFault>(pending_fault_.load()), pending_id_.load(), pending_time_ns_.load()});
      }
      forward(*actuator_side_, *vehicle_side_, to_vehicle_);
      forward(*vehicle_side_, *actuator_side_, to_actuator_);
    }
  }
  std::unique_ptr<can::CanBus> actuator_side_, vehicle_side_;
  can::CanFaultInjector to_vehicle_, to_actuator_;
  std::vector<can::CanFrame> frames_;
  std::atomic<bool> stop_{false}, pending_{false}, pending_to_vehicle_{false};
  std::atomic<int> pending_fault_{0};
  std::atomic<unsigned> pending_id_{0};
  std::atomic<std::int64_t> pending_time_ns_{0};
  core::SteadyClock clock_;
  std::thread thread_;
};

// What the drill process watches live, to find the steady state and to time its recovery action.
struct LiveView {
  std::string actuator_state;
  double speed_mps = 0.0;
  double lane_offset_m = 0.0;
  bool light_available = false;
};

struct DrillPaths {
  std::string db, summary, log_dir;
};

class DrillRun {
 public:
  DrillRun(const DrillSpec& spec, int index, const std::string& dir)
      : spec_(spec), domain_(kFirstDomain + index), sup_(executable_dir()) {
    const int proxy = kCanProxyBasePort + 4 * index;
    const int vehicle = proxy + 2, actuator = proxy + 3;
    proxy_actuator_side_ = "udp:127.0.0.1:" + std::to_string(proxy) + ",127.0.0.1:" + std::to_string(actuator);
    proxy_vehicle_side_ = "udp:127.0.0.1:" + std::to_string(proxy + 1) + ",127.0.0.1:" + std::to_string(vehicle);
    actuator_can_ = "udp:127.0.0.1:" + std::to_string(actuator) + ",127.0.0.1:" + std::to_string(proxy);
    twin_can_ = "udp:127.0.0.1:" + std::to_string(vehicle) + ",127.0.0.1:" + std::to_string(proxy + 1);
    ingest_ = "127.0.0.1:" + std::to_string(kIngestBasePort + index);
    if (spec.three_computers) {
      twin_can_ = three_computers::kTwinCan;
      actuator_can_ = three_computers::kActuatorCan;
    }
    paths_ = {dir + "/" + spec.name + ".db", dir + "/" + spec.name + ".summary.json", dir};
  }

  DrillVerdict run() {
    DrillVerdict failed;
    if (auto started = start(); !started) {
      failed.failures.push_back(started.error().message);
      sup_.stop_all(2.0);
      return failed;
    }
    if (!(spec_.during_lane_change ? wait_lane_change() : wait_steady())) {
      failed.failures.push_back("no " + std::string(spec_.during_lane_change ? "lane change" : "steady state") +
                                " within " + std::to_string(kSteadyTimeoutS) + " s: actuator unit " +
                                view_.actuator_state + ", speed " + std::to_string(view_.speed_mps) +
                                " m/s, lane offset " + std::to_string(view_.lane_offset_m) + " m");
      sup_.stop_all(2.0);
      return failed;
    }
    inject();
    observe();
    sup_.stop_all(3.0);
    injector_.reset();
    return judge_drill(spec_.expect, read_observations());
  }

  ~DrillRun() {
    sup_.stop_all(2.0);
    participant_.reset();
    netns_.reset();
    if (spec_.three_computers) three_computers::network_down();
  }

  const DrillPaths& paths() const { return paths_; }

 private:
  std::vector<std::string> processes() const {
    std::vector<std::string> p = {"vil-twin", "vil-planner", "vil-actuator", "vil-recorder"};
    if (spec_.spat_feed) p.emplace_back("vil-spat-ingest");
    return p;
  }

  std::string peers() const {
    std::string out;
    for (const auto& p : processes()) out += (out.empty() ? "" : ",") + p;
    return out;
  }

  core::Status start_child(const std::string& name, std::vector<std::string> args) {
    ChildSpec spec{name,
                   std::move(args),
                   paths_.log_dir + "/" + spec_.name + "." + name + ".log",
                   spec_.three_computers ? three_computers::host_of(name) : "",
                   {},
                   {}};
    if (!sup_.start(spec)) return core::make_error("cannot start " + name);
    return core::Ok{};
  }

  core::Status start() {
    std::filesystem::remove(paths_.db);
    std::filesystem::remove(paths_.summary);
    if (spec_.three_computers) {
      if (!three_computers::network_up()) return core::make_error("drill: " + three_computers::kScript + " up failed");
    } else {
      auto injector = CanLinkInjector::open(proxy_actuator_side_, proxy_vehicle_side_);
      if (!injector) return injector.error();
      injector_ = std::move(injector.value());
    }
    const std::string d = std::to_string(domain_);
    std::vector<std::string> common = {"--domain", d, "--mode", "realtime", "--peers", peers()};
    if (spec_.three_computers) common.insert(common.end(), {"--transport", "udp"});
    const auto with = [&](std::vector<std::string> extra) {
      extra.insert(extra.begin(), common.begin(), common.end());
      return extra;
    };
    const std::string scenario = !spec_.scenario.empty() ? spec_.scenario
                                 : spec_.spat_feed       ? "scenarios/short_actual.yaml"
                                                         : "scenarios/short.yaml";
    std::vector<std::string> planner = {};
    if (spec_.injection == Injection::kDdsLoss) planner = {"--dds-drop-percent", std::to_string(spec_.magnitude)};
    for (auto s :
         {start_child("vil-recorder", with({"--output", paths_.db})),
          start_child("vil-twin", with({"--scenario", scenario, "--summary", paths_.summary, "--can-bus", twin_can_})),
          start_child("vil-planner", with(planner)), start_child("vil-actuator", with({"--can-bus", actuator_can_}))}) {
      if (!s) return s;
    }
    if (spec_.spat_feed) {
      if (auto s = start_child("vil-spat-ingest", with({"--listen", ingest_})); !s) return s;
      ChildSpec rsu{"vil-rsu",
                    {"--destination", ingest_, "--signal-plan",
                     std::string(VIL_DEPLOY_DIR) + "/scenarios/corridor_1km/signal_plan.yaml", "--lights", "J1"},
                    paths_.log_dir + "/" + spec_.name + ".vil-rsu.log",
                    "",
                    {},
                    {}};
      if (spec_.injection == Injection::kClockJump) rsu.env = faketime_env();
      if (!sup_.start(rsu)) return core::make_error("cannot start vil-rsu");
    }
    return open_participant();
  }

  // libfaketime moves only CLOCK_REALTIME, by the offset in a file it
  // re-reads on every call; the drill writes the jump there.
  std::vector<std::string> faketime_env() {
    std::ofstream(faketime_file()) << "+0\n";
    return {"LD_PRELOAD=" + std::string(kLibFaketime), "FAKETIME_TIMESTAMP_FILE=" + faketime_file(),
            "FAKETIME_NO_CACHE=1", "FAKETIME_DONT_FAKE_MONOTONIC=1"};
  }
  std::string faketime_file() const { return paths_.log_dir + "/" + spec_.name + ".faketime"; }

  core::Status open_participant() {
    const std::string qos = std::string(VIL_DEPLOY_DIR) + "/qos/vil_qos.xml";
    dds::ParticipantOptions options{std::string(dds::process::kOperator), domain_, qos};
    if (spec_.three_computers) {
      netns_ = std::make_unique<NetnsEntry>("laptop");
      if (!netns_->entered()) return core::make_error("drill: cannot enter the network namespace 'laptop'");
      options.participant_profile = "participant/udp";
    }
    auto p = dds::Participant::create(options, clock_);
    if (!p) return p.error();
    participant_ = std::move(p.value());
    auto status = participant_->reader<msg::ActuatorStatus>(dds::topic::kActuatorStatus);
    auto loc = participant_->reader<msg::Localization>(dds::topic::kLocalization);
    auto spat = participant_->reader<msg::Spat>(dds::topic::kSpat);
    auto fault = participant_->writer<msg::FaultInjection>(dds::topic::kFaultInjection);
    auto request = participant_->writer<msg::OperatorRequest>(dds::topic::kOperatorRequest);
    if (!status || !loc || !spat || !fault || !request) return core::make_error("drill: cannot open its DDS entities");
    status.value().on_message([this](const msg::ActuatorStatus& s, const dds::SampleMeta&) {
      view_.actuator_state = actuator_state_name(s.state());
    });
    loc.value().on_message([this](const msg::Localization& l, const dds::SampleMeta&) {
      view_.speed_mps = l.speed_mps();
      view_.lane_offset_m = l.e_y_m();
    });
    spat.value().on_message([this](const msg::Spat& s, const dds::SampleMeta&) {
      for (const auto& g : s.signals()) {
        if (g.intersection_id() == "I1" && g.signal_group() == 1) view_.light_available = g.available();
      }
    });
    fault_writer_ = fault.value();
    request_writer_ = request.value();
    return core::Ok{};
  }

  // Drains the drill's readers for `s` seconds, or until `done`.
  void spin(
      double s, const std::function<bool()>& done = [] { return false; }) {
    const auto until = clock_.now_ns() + ns_of(s);
    while (clock_.now_ns() < until && !done() && !node::stop_requested()) {
      participant_->drain_readers();
      sup_.poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  bool steady_now() const {
    return view_.actuator_state == "ENGAGED" && view_.speed_mps >= kSteadySpeedMps &&
           (!spec_.spat_feed || view_.light_available);
  }

  bool wait_steady() {
    std::int64_t since = -1;
    bool steady = false;
    spin(kSteadyTimeoutS, [&] {
      since = steady_now() ? (since < 0 ? clock_.now_ns() : since) : -1;
      steady = since >= 0 && clock_.now_ns() - since >= ns_of(kSteadyHoldS);
      return steady;
    });
    return steady;
  }

  bool wait_lane_change() {
    bool underway = false;
    spin(kSteadyTimeoutS, [&] {
      underway = view_.actuator_state == "ENGAGED" && std::fabs(view_.lane_offset_m) >= kLaneChangeOffsetM;
      return underway;
    });
    return underway;
  }

  pid_t pid_of(const std::string& name) const {
    for (const auto& c : sup_.children()) {
      if (c.spec.name == name && !c.exited) return c.pid;
    }
    return -1;
  }

  void inject() {
    msg::FaultInjection f;
    f.target(spec_.target);
    f.fault(spec_.name);
    f.magnitude(spec_.magnitude);
    f.duration_s(spec_.observe_s);
    fault_writer_->publish(f);
    fault_ns_ = clock_.now_ns();
    switch (spec_.injection) {
      case Injection::kKill: kill(pid_of(spec_.target), SIGKILL); break;
      case Injection::kStop: kill(pid_of(spec_.target), SIGSTOP); break;
      case Injection::kStopSpatFeed: kill(pid_of("vil-rsu"), SIGKILL); break;
      case Injection::kCanLink:
        injector_->inject(spec_.target == "actuator->vehicle", *can::can_fault_from_string(spec_.can_fault),
                          spec_.can_id, ns_of(spec_.magnitude * 1e-3));
        break;
      case Injection::kDdsLoss: break;  // active since the planner's start
      case Injection::kRogueCommand: publish_rogue_commands(); break;
      case Injection::kJ2735Burst: send_malformed_burst(); break;
      case Injection::kPartition: (void)shell("ip -n " + spec_.target + " link set eth0 down"); break;
      case Injection::kClockJump:
        std::ofstream(faketime_file()) << (spec_.magnitude >= 0 ? "+" : "") << spec_.magnitude << "\n";
        break;
    }
  }

  void publish_rogue_commands() {
    auto rogue = dds::Participant::create({"vil-rogue", domain_, std::string(VIL_DEPLOY_DIR) + "/qos/vil_qos.xml"},
                                          rogue_clock_);
    if (!rogue) {
      spdlog::error("drill: the rogue participant could not be created ({}); nothing injected", rogue.error().message);
      return;
    }
    auto writer = rogue.value()->writer<msg::ControlCommand>(dds::topic::kControlCommand);
    if (!writer) {
      spdlog::error("drill: the rogue writer could not be created ({}); nothing injected", writer.error().message);
      return;
    }
    // Discovery takes seconds on a loaded machine; a writer that matched no reader would publish into nothing.
    spin(kRogueMatchTimeoutS, [&] { return writer.value()->matched_readers() > 0; });
    if (writer.value()->matched_readers() == 0) {
      spdlog::error("drill: the rogue writer matched no reader within {} s; nothing injected", kRogueMatchTimeoutS);
      return;
    }
    // The writer has matched the actuator unit's reader; the reader's side of
    // discovery may lag, and a sample it drops waits for a repair. Let it settle,
    // so that detection is timed from a NaN the actuator unit can receive.
    spin(0.5);
    fault_ns_ = clock_.now_ns();  // the first rogue command leaves now
    msg::ControlCommand c;
    // magnitude 0: NaN; else this acceleration [m/s^2], outside the unit's envelope.
    c.accel_mps2(spec_.magnitude == 0 ? std::nan("") : static_cast<double>(spec_.magnitude));
    c.curvature_1pm(0.0);
    for (int i = 0; i < 10; ++i) {
      writer.value()->publish(c);
      spin(0.01);
    }
    (void)writer.value()->wait_for_acknowledgments(500'000'000);
    rogue_ = std::move(rogue.value());
  }

  void send_malformed_burst() {
    auto socket = spat::UdpSocket::sender_to(ingest_);
    if (!socket) return;
    std::mt19937 rng(9);
    std::vector<std::uint8_t> packet;
    for (int i = 0; i < spec_.magnitude; ++i) {
      packet.resize(1 + rng() % 200);
      for (auto& b : packet) b = static_cast<std::uint8_t>(rng());
      (void)socket.value().send(packet);
      if (i % 50 == 49)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));  // a burst, not a flood of the socket buffer
    }
  }

  void observe() {
    if (!spec_.expect.recovery) {
      spin(spec_.observe_s);
      return;
    }
    spin(spec_.observe_s - 4.0, [&] { return view_.actuator_state == "FAILSAFE" && view_.speed_mps < 0.1; });
    spin(1.0);
    if (spec_.injection == Injection::kStop) kill(pid_of(spec_.target), SIGCONT);
    if (spec_.injection == Injection::kPartition) (void)shell("ip -n " + spec_.target + " link set eth0 up");
    spin(1.0);
    request(msg::OPERATOR_RESET);
    recovery_ns_ = clock_.now_ns();
    // READY, and held there for a while: a reset alone hands no authority back.
    spin(1.0, [&] { return view_.actuator_state == "READY"; });
    spin(kHoldReadyS);
    if (spec_.expect.operator_engages) {
      request(msg::OPERATOR_ENGAGE);
      engage_ns_ = clock_.now_ns();
    }
    spin(spec_.expect.recovery_bound_s + 0.5);
  }

  void request(msg::OperatorAction action) {
    msg::OperatorRequest r;
    r.action(action);
    r.operator_name("vil drill");
    request_writer_->publish(r);
  }

  DrillObservations read_observations() {
    DrillObservations o;
    o.fault_ns = fault_ns_;
    o.recovery_ns = recovery_ns_;
    o.engage_ns = engage_ns_;
    auto reader = recording::RecordingReader::open(paths_.db);
    if (!reader) return o;
    std::vector<StreamSample> streams;
    RecordingDecoder decoder;
    decoder.on_any([&](const recording::RecordedSample& s) {
      streams.push_back({s.topic + " from " + s.source, s.sequence_number, s.source_stamp_ns});
      if (s.topic == dds::topic::kFaultInjection) o.fault_recorded = true;
    });
    observe(decoder, o);
    if (auto read = decoder.read(*reader.value()); !read) {
      spdlog::warn("drill {}: {}", spec_.name, read.error().message);
    }
    if (!decoder.undecodable().empty()) {
      spdlog::warn("drill {}: samples that do not decode, left out: {}", spec_.name, decoder.undecodable_summary());
    }
    o.gaps = sequence_gaps(std::move(streams));
    if (auto summary = artifacts::read_twin_summary(paths_.summary)) {
      o.collisions = static_cast<int>(summary.value().ego_collisions);
    } else {
      spdlog::warn("drill {}: {}", spec_.name, summary.error().message);
    }
    return o;
  }

  void observe(RecordingDecoder& decoder, DrillObservations& o) const {
    using Sample = recording::RecordedSample;
    decoder.on<msg::ActuatorStatus>(dds::topic::kActuatorStatus, [&o](const msg::ActuatorStatus& a, const Sample& s) {
      o.status.push_back({s.source_stamp_ns, actuator_state_name(a.state()), a.reason()});
    });
    decoder.on<msg::Localization>(dds::topic::kLocalization, [&o](const msg::Localization& l, const Sample& s) {
      o.motion.push_back({s.source_stamp_ns, l.speed_mps(), l.accel_mps2(), l.e_y_m()});
    });
    if (spec_.spat_feed) {
      decoder.on<msg::Spat>(dds::topic::kSpat, [&o](const msg::Spat& sp, const Sample& s) {
        for (const auto& g : sp.signals()) {
          if (g.intersection_id() == "I1" && g.signal_group() == 1)
            o.spat.push_back({s.source_stamp_ns, g.available()});
        }
      });
    }
    decoder.on<msg::Heartbeat>(dds::topic::kHeartbeat, [&o](const msg::Heartbeat& hb, const Sample& s) {
      if (s.source != dds::process::kSpatIngest) return;
      for (const auto& c : hb.counters()) {
        if (c.name() == "rejected_packets") o.rejected_packets = std::max<std::uint64_t>(o.rejected_packets, c.value());
      }
    });
  }

  const DrillSpec& spec_;
  int domain_;
  Supervisor sup_;
  core::SteadyClock clock_;
  LaggingClock rogue_clock_{clock_, ns_of(spec_.stamp_age_s)};
  DrillPaths paths_;
  std::string proxy_actuator_side_, proxy_vehicle_side_, actuator_can_, twin_can_, ingest_;
  std::unique_ptr<CanLinkInjector> injector_;
  std::unique_ptr<NetnsEntry> netns_;  // before participant_: left only after the participant is gone
  std::unique_ptr<dds::Participant> participant_, rogue_;
  dds::Writer<msg::FaultInjection>* fault_writer_ = nullptr;
  dds::Writer<msg::OperatorRequest>* request_writer_ = nullptr;
  LiveView view_;
  std::int64_t fault_ns_ = 0, recovery_ns_ = -1, engage_ns_ = -1;
};

std::string number(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return v < 0 ? std::string("-") : o.str();
}

nlohmann::json verdict_json(const DrillSpec& d, const DrillVerdict& v) {
  return {{"drill", d.name},
          {"passed", v.passed},
          {"speed_at_fault_mps", v.speed_at_fault_mps},
          {"detection_s", v.detection_s},
          {"state", v.state_reached},
          {"reason", v.reason},
          {"peak_decel_mps2", v.peak_decel_mps2},
          {"peak_jerk_mps3", v.peak_jerk_mps3},
          {"standstill_s", v.standstill_s},
          {"standstill_offset_m", v.standstill_offset_m},
          {"recovery_s", v.recovery_s},
          {"failures", v.failures}};
}

void print_catalogue() {
  for (const auto& d : drill_catalogue()) {
    // At least one space after the name, however long: tests/drill/check_catalogue.cmake reads it.
    std::cout << std::left << std::setw(31) << d.name << ' ' << d.fault << "\n"
              << std::setw(32) << ""
              << "-> " << d.response << "\n";
  }
}

}  // namespace

int cmd_drill(const DrillArgs& args) {
  if (args.list) {
    print_catalogue();
    return 0;
  }
  std::vector<std::pair<int, const DrillSpec*>> chosen;
  const auto& catalogue = drill_catalogue();
  for (std::size_t i = 0; i < catalogue.size(); ++i) {
    const bool named = std::find(args.names.begin(), args.names.end(), catalogue[i].name) != args.names.end();
    if (args.all || named) chosen.emplace_back(static_cast<int>(i), &catalogue[i]);
  }
  for (const auto& n : args.names) {
    if (std::none_of(catalogue.begin(), catalogue.end(), [&](const DrillSpec& d) { return d.name == n; })) {
      spdlog::error("drill: no drill named '{}' (vil drill --list shows the catalogue)", n);
      return 2;
    }
  }
  if (chosen.empty()) {
    spdlog::error("drill: name a drill, or --all (vil drill --list shows the catalogue)");
    return 2;
  }
  std::string dir = args.dir;
  if (dir.empty()) {
    char tmpl[] = "/tmp/vil-drill-XXXXXX";
    dir = mkdtemp(tmpl) != nullptr ? tmpl : "/tmp";
  }
  std::filesystem::create_directories(dir);
  auto verdicts = nlohmann::json::array();
  int failed = 0;
  for (const auto& [index, spec] : chosen) {
    spdlog::info("drill {}: {}", spec->name, spec->fault);
    DrillRun run(*spec, index, dir);
    const auto v = run.run();
    failed += v.passed ? 0 : 1;
    spdlog::info(
        "drill {}: {}  detection {} s  {} ({})  peak decel {} m/s^2  peak jerk {} m/s^3  standstill {} s, {} m off "
        "its lane's centre{}",
        spec->name, v.passed ? "PASSED" : "FAILED", number(v.detection_s, 3), v.state_reached, v.reason,
        number(v.peak_decel_mps2, 2), number(v.peak_jerk_mps3, 2), number(v.standstill_s, 2),
        number(v.standstill_offset_m, 2), v.recovery_s >= 0 ? "  recovery " + number(v.recovery_s, 2) + " s" : "");
    for (const auto& f : v.failures) spdlog::error("  {}: {}", spec->name, f);
    verdicts.push_back(verdict_json(*spec, v));
    if (node::stop_requested()) break;
  }
  if (!args.json.empty()) {
    if (auto ok = artifacts::write_json_file(args.json, verdicts); !ok) {
      spdlog::error("drills: {}", ok.error().message);
      failed += 1;
    }
  }
  spdlog::info("drills: {} of {} passed; recordings and logs in {}", verdicts.size() - failed, verdicts.size(), dir);
  return failed == 0 ? 0 : 1;
}

}  // namespace vil::front
