// vil: the operator's front door. Launches and supervises the processes of a
// run, records, and reads recordings; it holds none of their logic.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include "actuator.h"
#include "cpu_split.hpp"
#include "domain_pick.hpp"
#include "drill.hpp"
#include "experiment.hpp"
#include "experiment_config.hpp"
#include "latency.hpp"
#include "localization.h"
#include "msg_names.hpp"
#include "operator.h"
#include "planner_inputs.hpp"
#include "planner_snapshot.hpp"
#include "recording_decoder.hpp"
#include "spat.h"
#include "supervisor.hpp"
#include "vil/dds/cdr.hpp"
#include "vil/dds/message_registry.hpp"
#include "vil/dds/security_policy.hpp"
#include "vil/dds/topics.hpp"
#include "vil/j2735/hex.hpp"
#include "vil/j2735/json.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_cli.hpp"
#include "vil/node/node_runtime.hpp"
#include "vil/recording/recording.hpp"
#include "world.h"

namespace {

using vil::front::ChildSpec;
using vil::front::Supervisor;

struct RunArgs {
  std::string scenario;
  double duration_s = 60.0;
  std::string mode = "lockstep";
  std::string record;
  std::string record_exclude;  // topics the recorder leaves out, comma-separated
  std::int64_t seed = -1;
  double demand_scale = -1.0;  // negative: as configured
  int domain = -1;
  double discovery_timeout_s = 20.0;
  std::string vehicle;  // empty: as configured
  std::string strategy;
  std::string summary;         // the twin's SUMO summary (JSON)
  std::string sumo_binary;     // non-empty: SUMO over libtraci, started as this binary (sumo-gui to watch)
  std::string transport;       // empty: as configured
  std::string secure;          // DDS Security PKI folder; empty: off
  std::string planner_config;  // empty: the planner's default file
  bool check_config = false;   // only check every process's configuration
};

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) {
    out += (out.empty() ? "" : ",") + i;
  }
  return out;
}

// A free domain of 100-199, searched from one the process id picks.
std::optional<int> private_domain() {
  return vil::front::pick_free_domain(100, 100, static_cast<int>(getpid() % 100), {},
                                      vil::front::domain_in_use_on_host);
}

std::vector<ChildSpec> run_children(const RunArgs& a, int domain) {
  std::vector<std::string> processes = {"vil-twin", "vil-planner", "vil-actuator"};
  if (!a.record.empty()) {
    processes.emplace_back("vil-recorder");
  }
  std::vector<std::string> common = {"--domain", std::to_string(domain), "--mode", a.mode, "--peers", join(processes)};
  if (!a.transport.empty()) {
    common.insert(common.end(), {"--transport", a.transport});
  }
  if (!a.secure.empty()) {
    common.insert(common.end(), {"--secure", a.secure});
  }
  std::vector<ChildSpec> specs;
  for (const auto& p : processes) {
    ChildSpec s{p, common, "", "", {}, {}};
    if (p == "vil-twin") {
      if (a.mode == "lockstep") {
        s.args.insert(s.args.end(), {"--duration-s", std::to_string(a.duration_s)});
      }
      if (!a.scenario.empty()) {
        s.args.insert(s.args.end(), {"--scenario", a.scenario});
      }
      if (a.seed >= 0) {
        s.args.insert(s.args.end(), {"--seed", std::to_string(a.seed)});
      }
      if (a.demand_scale >= 0.0) {
        s.args.insert(s.args.end(), {"--demand-scale", vil::front::demand_scale_text(a.demand_scale)});
      }
      if (!a.summary.empty()) {
        s.args.insert(s.args.end(), {"--summary", a.summary});
      }
      if (!a.sumo_binary.empty()) {
        s.args.insert(s.args.end(), {"--sumo-backend", "libtraci", "--sumo-binary", a.sumo_binary});
      }
    }
    if (p == "vil-planner" && !a.planner_config.empty()) {
      s.args.insert(s.args.end(), {"--config", a.planner_config});
    }
    if (p == "vil-twin" && !a.vehicle.empty()) {
      s.args.insert(s.args.end(), {"--vehicle-link", a.vehicle});
    }
    if (p == "vil-actuator" && !a.vehicle.empty()) {
      s.args.insert(s.args.end(), {"--can-bus", a.vehicle == "can" ? "auto" : "none"});
    }
    if (p == "vil-planner" && !a.strategy.empty()) {
      s.args.insert(s.args.end(), {"--strategy", a.strategy});
    }
    if (p == "vil-recorder") {
      s.args.insert(s.args.end(), {"--output", a.record});
      if (!a.record_exclude.empty()) s.args.insert(s.args.end(), {"--exclude", a.record_exclude});
    }
    specs.push_back(std::move(s));
  }
  return specs;
}

// The experiment's settings: its YAML, and over it each flag given.
vil::core::Result<vil::front::ExperimentArgs> experiment_settings(const std::string& path,
                                                                  const vil::front::ExperimentArgs& flags,
                                                                  const CLI::App& cmd) {
  auto file = vil::config::ConfigReader::from_file(path);
  if (!file) return file.error();
  vil::front::ExperimentArgs e = flags;
  if (auto ok = vil::front::read_experiment_config(file.value(), e); !ok) return ok.error();
  const auto given = [&](const char* flag) { return cmd.count(flag) > 0; };
  if (given("--runs")) e.runs = flags.runs;
  if (given("--first-seed")) e.first_seed = flags.first_seed;
  if (given("--strategies")) e.strategies = flags.strategies;
  if (given("--demand-scale")) {
    if (auto ok = vil::front::demand_scales_valid(flags.demand_scales); !ok) {
      return vil::core::make_error("--demand-scale: " + ok.error().message);
    }
    e.demand_scales = flags.demand_scales;
  }
  if (given("--scenario")) e.scenario = flags.scenario;
  if (given("--planner-config")) e.planner_config = flags.planner_config;
  if (given("--jobs")) e.jobs = flags.jobs;
  if (given("--cpu-per-run")) e.cpu_per_run = flags.cpu_per_run;
  if (given("--first-domain")) e.first_domain = flags.first_domain;
  if (given("--duration-s")) e.duration_s = flags.duration_s;
  if (given("--executor")) e.executor = flags.executor;
  if (given("--partition")) e.slurm.partition = flags.slurm.partition;
  if (given("--time-limit")) e.slurm.time_limit = flags.slurm.time_limit;
  if (given("--cpus-per-task")) e.slurm.cpus_per_task = flags.slurm.cpus_per_task;
  if (given("--sbatch-option")) e.slurm.sbatch_options = flags.slurm.sbatch_options;
  if (!e.planner_config.empty()) {
    e.planner_config = vil::config::resolve_config_path(e.planner_config, VIL_DEPLOY_DIR);
    if (!std::ifstream(e.planner_config).good()) {
      return vil::core::make_error("planner_config: no file '" + e.planner_config + "'");
    }
    e.planner_config = std::filesystem::absolute(e.planner_config).string();
  }
  return e;
}

int cmd_run(const RunArgs& a) {
  const std::optional<int> domain_pick = a.domain >= 0 ? std::optional<int>(a.domain) : private_domain();
  if (!domain_pick) {
    spdlog::error("run: every DDS domain of 100-199 is in use on this host; give one with --domain");
    return 2;
  }
  const int domain = *domain_pick;
  const auto specs = run_children(a, domain);
  if (!vil::front::configurations_valid(specs, "run")) {
    return vil::node::kExitRefusedToStart;
  }
  if (a.check_config) {
    spdlog::info("run: every process's configuration is valid (--check-config)");
    return 0;
  }
  Supervisor sup(vil::front::executable_dir());
  for (const auto& s : specs) {
    if (!sup.start(s)) {
      spdlog::error("cannot start {}", s.name);
      return 2;
    }
  }
  spdlog::info("run: {} mode, domain {}, {} s{}", a.mode, domain, a.duration_s,
               a.record.empty() ? "" : ", recording to " + a.record);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  vil::front::RunWatch watch;
  watch.wall_limit_s = a.mode == "realtime" ? a.duration_s : -1.0;
  watch.first_ends_run = a.mode == "lockstep";
  const auto end = vil::front::watch_run(sup, watch, [] { return vil::node::stop_requested(); });
  const bool failed = end.failed;
  sup.stop_all(2.0);
  int code = 0;
  for (const auto& c : sup.children()) {
    if (end.stuck_in_teardown.count(c.spec.name) > 0) {
      spdlog::warn("  {:<13} {:<22} STOPPED IN TEARDOWN: alive {:.0f} s after the twin ended the run", c.spec.name,
                   c.how, watch.teardown_grace_s);
      continue;
    }
    const char* verdict = c.exit_code == 0                                   ? "ok"
                          : c.exit_code == vil::node::kExitPeersNeverMatched ? "NEVER MATCHED ITS PEERS"
                          : c.exit_code == vil::node::kExitLockstepFailed    ? "LOCKSTEP FAILED"
                          : c.exit_code == vil::node::kExitRefusedToStart    ? "REFUSED TO START"
                                                                             : "FAILED";
    spdlog::info("  {:<13} {:<22} {}", c.spec.name, c.how, verdict);
    code = c.exit_code == 0 ? code : 1;
  }
  spdlog::info("run: {} after {:.1f} s wall time", code == 0 && !failed ? "completed" : "FAILED", elapsed_s());
  // One line, read by `vil experiment` and bench_time_split: CPU seconds per process.
  std::string split;
  for (const auto& c : sup.children()) split += fmt::format(" {}={:.2f}", c.spec.name, c.cpu_s);
  spdlog::info("{}{} wall_s={:.2f}", vil::front::kCpuSplitTag, split.empty() ? split : split.substr(1), elapsed_s());
  return failed ? 1 : code;
}

int cmd_record(int domain, const std::string& output, const std::string& mode, double duration_s) {
  Supervisor sup(vil::front::executable_dir());
  ChildSpec s{"vil-recorder",
              {"--domain", std::to_string(domain), "--mode", mode, "--output", output, "--duration-s",
               std::to_string(duration_s)},
              "",
              "",
              {},
              {}};
  if (!sup.start(s)) {
    return 2;
  }
  while (!sup.all_exited()) {
    if (vil::node::stop_requested()) {
      sup.stop_all(2.0);
    }
    sup.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return sup.children().front().exit_code;
}

std::string runtime_topic_names() {
  std::string names;
  for (const auto& t : vil::dds::kTopics) names += (names.empty() ? "" : ", ") + std::string(t.name);
  return names;
}

// A topic that a recording holds no sample of is said so, with the reason when it was recorded excluded.
void warn_no_sample(vil::recording::RecordingReader& reader, const std::string& file, const std::string& topic) {
  const auto excluded = reader.metadata("excluded_topics");
  const bool was_excluded = excluded && ("," + excluded.value() + ",").find("," + topic + ",") != std::string::npos;
  spdlog::warn("{}: no sample of '{}'{}", file, topic,
               was_excluded ? " (it was recorded with the topic excluded: " + excluded.value() + ")" : "");
}

// Writes the planner's inputs as they stood at time t (the newest sample of
// each input topic stamped at or before t) in the `vil plan` snapshot format.
int cmd_snapshot(const std::string& file, double t_s, const std::string& strategy) {
  auto reader = vil::recording::RecordingReader::open(file);
  if (!reader) {
    spdlog::error("{}", reader.error().message);
    return 2;
  }
  const auto t_ns = static_cast<std::int64_t>(t_s * 1e9);
  vil::msg::Localization loc;
  vil::msg::WorldVehicles world;
  vil::msg::Spat spat;
  vil::msg::ActuatorStatus status;
  bool have_loc = false;
  // Per signal, the stamp of the SPaT that first showed its current green.
  std::map<std::pair<std::string, int>, std::int64_t> green_since_ns;
  const auto watch_greens = [&](std::int64_t stamp_ns) {
    for (const auto& g : spat.signals()) {
      const auto key = std::make_pair(g.intersection_id(), static_cast<int>(g.signal_group()));
      if (g.phase() != vil::msg::PHASE_GREEN) {
        green_since_ns[key] = -1;
      } else if (green_since_ns.count(key) != 0 && green_since_ns[key] < 0) {
        green_since_ns[key] = stamp_ns;
      }
    }
  };
  std::int64_t last_stamp_ns = -1;
  using Sample = vil::recording::RecordedSample;
  vil::front::RecordingDecoder decoder;
  const auto upto = [t_ns](auto& into) {
    return [t_ns, &into](const auto& m, const Sample& s) {
      if (s.source_stamp_ns <= t_ns) into = m;
    };
  };
  decoder.on_any([&](const Sample& s) { last_stamp_ns = std::max(last_stamp_ns, s.source_stamp_ns); })
      .on<vil::msg::Localization>(vil::dds::topic::kLocalization,
                                  [&](const vil::msg::Localization& m, const Sample& s) {
                                    if (s.source_stamp_ns > t_ns) return;
                                    loc = m;
                                    have_loc = true;
                                  })
      .on<vil::msg::WorldVehicles>(vil::dds::topic::kWorldVehicles, upto(world))
      .on<vil::msg::Spat>(vil::dds::topic::kSpat,
                          [&](const vil::msg::Spat& m, const Sample& s) {
                            if (s.source_stamp_ns > t_ns) return;
                            spat = m;
                            watch_greens(s.source_stamp_ns);
                          })
      .on<vil::msg::ActuatorStatus>(vil::dds::topic::kActuatorStatus, upto(status));
  const auto ok = decoder.read(*reader.value());
  if (!decoder.undecodable().empty()) {
    spdlog::warn("{}: samples that do not decode, left out: {}", file, decoder.undecodable_summary());
  }
  if (ok && t_ns > last_stamp_ns) {
    spdlog::error("--snapshot-at: {} s is after the end of {} (its last sample at {:.3f} s)", t_s, file,
                  1e-9 * static_cast<double>(last_stamp_ns));
    return 2;
  }
  if (!ok || !have_loc) {
    spdlog::error("{}: no localization at or before t = {} s", file, t_s);
    return 2;
  }
  vil::planner_node::PlannerSnapshot snapshot;
  snapshot.strategy = vil::planner::parse_strategy(strategy).value_or(vil::planner::Strategy::kProposed);
  auto& in = snapshot.inputs;
  in.time_s = t_s;
  vil::planner_node::take_localization(loc, in.ego);
  in.ego.torque_nm = status.wheel_torque_request_nm();
  vil::planner_node::take_world(world, in.vehicles);
  vil::planner_node::take_spat(spat, in.signals);
  for (std::size_t i = 0; i < in.signals.size(); ++i) {
    // A green whose onset the recording holds carries its age (the planner's blocked-queue rule needs it).
    const auto& s = spat.signals()[i];
    const auto since = green_since_ns.find(std::make_pair(s.intersection_id(), static_cast<int>(s.signal_group())));
    if (in.signals[i].phase == vil::planner::LightPhase::kGreen && since != green_since_ns.end() && since->second >= 0)
      in.signals[i].green_elapsed_s = 1e-9 * static_cast<double>(t_ns - since->second);
  }
  std::cout << vil::planner_node::planner_snapshot_yaml(
      snapshot, fmt::format("snapshot of {} at t = {:.3f} s; its road: the planner configuration's", file, t_s));
  return 0;
}

int cmd_dump(const std::string& file, const std::string& topic, bool digest) {
  auto reader = vil::recording::RecordingReader::open(file);
  if (!reader) {
    spdlog::error("{}", reader.error().message);
    return 2;
  }
  if (digest) {
    auto digests = reader.value()->payload_digests();
    if (!digests) {
      spdlog::error("{}", digests.error().message);
      return 2;
    }
    for (const auto& [name, hex] : digests.value()) {
      std::printf("%s\n", nlohmann::ordered_json{{"topic", name}, {"digest", hex}}.dump().c_str());
    }
    return 0;
  }
  if (!topic.empty() && vil::dds::find_topic(topic) == nullptr) {
    spdlog::error("--topic: '{}' is not a topic of this runtime ({})", topic, runtime_topic_names());
    return 2;
  }
  std::map<std::string, std::unique_ptr<eprosima::fastdds::dds::TopicDataType>> types;
  std::uint64_t undecodable = 0, printed = 0;
  auto status = reader.value()->for_each(topic, [&](const vil::recording::RecordedSample& s) {
    const auto* info = vil::dds::find_message_type(s.type);
    auto& type = types[s.type];
    if (info != nullptr && !type) {
      type = info->make_type_support();
    }
    nlohmann::ordered_json line{{"topic", s.topic},
                                {"source", s.source},
                                {"sequence_number", s.sequence_number},
                                {"source_stamp_ns", static_cast<std::int64_t>(s.source_stamp_ns)},
                                {"receive_stamp_ns", static_cast<std::int64_t>(s.receive_stamp_ns)}};
    void* sample = type ? type->createData() : nullptr;
    if (sample != nullptr && vil::dds::from_cdr(*type, s.data, sample)) {
      line["data"] = info->to_json(sample);
    } else {
      ++undecodable;
    }
    if (sample != nullptr) {
      type->deleteData(sample);
    }
    std::printf("%s\n", line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    ++printed;
    return true;
  });
  if (!status) {
    spdlog::error("{}", status.error().message);
    return 2;
  }
  if (printed == 0 && !topic.empty()) warn_no_sample(*reader.value(), file, topic);
  if (undecodable > 0) {
    spdlog::warn("{} samples could not be decoded", undecodable);
  }
  return 0;
}

// Sends one operator request to the actuator unit on `domain` and reports
// the transition it caused: 0 when the unit changed state, 1 when it did
// not (the reason is printed), 2 when no actuator unit answered.
int cmd_operator(const std::string& action, int domain, double timeout_s, const std::string& name) {
  const vil::core::SteadyClock clock;
  auto participant = vil::dds::Participant::create(
      {std::string(vil::dds::process::kOperator), domain, std::string(VIL_DEPLOY_DIR) + "/qos/vil_qos.xml"}, clock);
  if (!participant) {
    spdlog::error("{}", participant.error().message);
    return 2;
  }
  auto& p = *participant.value();
  auto writer = p.writer<vil::msg::OperatorRequest>(vil::dds::topic::kOperatorRequest);
  auto reader = p.reader<vil::msg::ActuatorStatus>(vil::dds::topic::kActuatorStatus);
  if (!writer || !reader) {
    spdlog::error("{}", !writer ? writer.error().message : reader.error().message);
    return 2;
  }
  std::optional<vil::msg::ActuatorStatus> latest;
  reader.value().on_message([&](const vil::msg::ActuatorStatus& s, const vil::dds::SampleMeta&) { latest = s; });
  const auto deadline = clock.now_ns() + vil::core::s_to_ns(timeout_s);
  const auto wait_for = [&](const std::function<bool()>& done) {
    while (!done() && clock.now_ns() < deadline && !vil::node::stop_requested()) {
      p.drain_readers();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return done();
  };
  if (!wait_for([&] { return latest.has_value() && writer.value()->matched_readers() > 0; })) {
    spdlog::error("operator: no vil-actuator answered on domain {} within {} s", domain, timeout_s);
    return 2;
  }
  const auto before = *latest;
  vil::msg::OperatorRequest request;
  request.action(action == "reset" ? vil::msg::OPERATOR_RESET : vil::msg::OPERATOR_ENGAGE);
  request.operator_name(name);
  writer.value()->publish(request);
  if (!wait_for([&] { return latest->transitions() != before.transitions(); })) {
    std::cout << "vil-actuator stays " << vil::front::actuator_state_name(latest->state()) << " (" << latest->reason()
              << "): " << action << " has no effect in this state\n";
    return 1;
  }
  std::cout << "vil-actuator: " << vil::front::actuator_state_name(before.state()) << " -> "
            << vil::front::actuator_state_name(latest->state()) << " (" << latest->reason() << ")\n";
  if (action == "reset") std::cout << "authority returns with: vil operator engage --domain " << domain << "\n";
  return 0;
}

// One JSON object per input line; a bad line prints {"error": ...} and the
// exit code is 1 if any line was bad.
int cmd_spat_decode(const std::string& input) {
  std::ifstream file;
  if (input != "-") {
    file.open(input);
    if (!file) {
      spdlog::error("spat decode: cannot read '{}'", input);
      return 2;
    }
  }
  std::istream& in = input == "-" ? std::cin : file;
  int bad = 0;
  std::string line;
  while (std::getline(in, line)) {
    auto bytes = vil::j2735::parse_hex_line(line);
    if (bytes && bytes.value().empty()) {
      continue;
    }
    const nlohmann::ordered_json out =
        bytes ? vil::j2735::decode_to_json(bytes.value()) : nlohmann::ordered_json{{"error", bytes.error().message}};
    bad += out.contains("error") ? 1 : 0;
    std::cout << out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  }
  return bad > 0 ? 1 : 0;
}

struct RecordArgs {
  int domain = 0;
  std::string output;
  std::string mode = "realtime";
  double duration_s = 0.0;
};

struct DumpArgs {
  std::string file;
  std::string topic;
  bool digest = false;
  double snapshot_at = -1.0;
  std::string snapshot_strategy = "proposed";
};

struct PlanArgs {
  std::string snapshot;
  std::string config;
  bool no_cpu_limit = false;
};

struct OperatorArgs {
  std::string action;
  int domain = 0;
  double timeout_s = 5.0;
  std::string name = std::getenv("USER") != nullptr ? std::getenv("USER") : "operator";
};

struct ReportArgs {
  std::string dir, out, command = "vil experiment";
};

// Every subcommand's parsed flags, and which one was given.
struct Commands {
  RunArgs run;
  RecordArgs record;
  DumpArgs dump;
  PlanArgs plan;
  std::string spat_input = "-";
  OperatorArgs op;
  vil::front::ExperimentArgs experiment;  // the flags; experiment_settings puts the given ones over the YAML's
  std::string experiment_config = std::string(VIL_DEPLOY_DIR) + "/config/experiment.yaml";
  ReportArgs report;
  vil::front::DrillArgs drill;
  std::string policy_dir;
  vil::front::LatencyArgs latency;
  std::string task_dir;
  int task_index = -1;
  CLI::App *run_cmd = nullptr, *record_cmd = nullptr, *plan_cmd = nullptr, *spat_decode_cmd = nullptr,
           *op_cmd = nullptr, *experiment_cmd = nullptr, *report_cmd = nullptr, *drill_cmd = nullptr,
           *policy_cmd = nullptr, *latency_cmd = nullptr, *task_cmd = nullptr;
};

void add_run_command(CLI::App& app, Commands& c) {
  RunArgs& run = c.run;
  auto* run_cmd = c.run_cmd = app.add_subcommand("run", "start twin, planner and actuator unit and supervise them");
  run_cmd->add_option("--scenario", run.scenario, "scenario YAML (default: the twin's configured scenario)");
  run_cmd->add_option("--duration-s", run.duration_s, "simulated (lockstep) or wall (realtime) seconds")
      ->check(vil::node::positive_number())
      ->capture_default_str();
  run_cmd->add_option("--mode", run.mode, "realtime|lockstep")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->capture_default_str();
  run_cmd->add_option("--record", run.record, "record every topic into this SQLite file");
  run_cmd->add_option("--record-exclude", run.record_exclude,
                      "topics --record leaves out, comma-separated (for example clock/tick,clock/ack)");
  run_cmd->add_option("--seed", run.seed, "traffic seed")->check(vil::node::non_negative_number());
  run_cmd->add_option("--demand-scale", run.demand_scale, "SUMO's scale of the scenario's demand (default: the twin's)")
      ->check(CLI::Range(vil::twin::kMinDemandScale, vil::twin::kMaxDemandScale));
  run_cmd->add_option("--summary", run.summary, "write the twin's SUMO summary (collisions, ego trip) as JSON");
  run_cmd->add_option("--sumo-binary", run.sumo_binary,
                      "run SUMO as its own process over libtraci: sumo, or sumo-gui to watch the run");
  run_cmd->add_option("--domain", run.domain, "DDS domain (default: a private one)")->check(CLI::Range(0, 232));
  run_cmd
      ->add_option("--vehicle", run.vehicle,
                   "can: virtual vehicle driven over CAN (the configured default); none: constant-speed ego")
      ->check(CLI::IsMember({"none", "can"}));
  run_cmd->add_option("--transport", run.transport, "DDS transport of every process: default|shm|udp")
      ->check(CLI::IsMember({"default", "shm", "udp"}));
  run_cmd->add_option("--secure", run.secure, "DDS Security for every process, with the PKI in this folder")
      ->check(CLI::ExistingDirectory);
  run_cmd->add_option("--planner-config", run.planner_config, "the planner's YAML (default: config/planner.yaml)")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--strategy", run.strategy, "planner strategy (default: the planner's configuration)")
      ->check(CLI::IsMember(vil::front::kExperimentStrategies));
  run_cmd->add_flag("--check-config", run.check_config,
                    "only let every process of the run check its configuration (every run does first): 0 valid, "
                    "2 refused");
}

void add_record_and_dump_commands(CLI::App& app, Commands& c) {
  auto* rec_cmd = c.record_cmd = app.add_subcommand("record", "record every topic of a domain into an SQLite file");
  rec_cmd->add_option("--domain", c.record.domain, "DDS domain")->required()->check(CLI::Range(0, 232));
  rec_cmd->add_option("--output,-o", c.record.output, "recording file")->required();
  rec_cmd->add_option("--mode", c.record.mode, "realtime|lockstep")->check(CLI::IsMember({"realtime", "lockstep"}));
  rec_cmd->add_option("--duration-s", c.record.duration_s, "stop after this long (0: until Ctrl-C)");

  auto* dump_cmd = app.add_subcommand("dump", "print a recording as JSON lines");
  dump_cmd->add_option("file", c.dump.file, "recording")->required()->check(CLI::ExistingFile);
  dump_cmd->add_option("--topic", c.dump.topic, "only this topic");
  dump_cmd->add_flag("--digest", c.dump.digest, "print one payload digest per topic instead");
  dump_cmd
      ->add_option("--snapshot-at", c.dump.snapshot_at, "write the planner snapshot at this simulated time [s] instead")
      ->check(vil::node::non_negative_number());
  dump_cmd->add_option("--strategy", c.dump.snapshot_strategy, "strategy written into the snapshot")
      ->check(CLI::IsMember(vil::front::kExperimentStrategies));
}

void add_plan_spat_and_operator_commands(CLI::App& app, Commands& c) {
  auto* plan_cmd = c.plan_cmd = app.add_subcommand("plan", "plan one snapshot offline (runs vil-plan)");
  plan_cmd->add_option("snapshot", c.plan.snapshot, "snapshot YAML or JSON")->required();
  plan_cmd->add_option("--config", c.plan.config, "planner configuration (default: the shipped planner.yaml)");
  plan_cmd->add_flag("--no-cpu-limit", c.plan.no_cpu_limit,
                     "solve to convergence however long it takes (the planner gives each solve 1 s of CPU)");

  auto* spat_cmd = app.add_subcommand("spat", "J2735 SPaT/MAP tools");
  c.spat_decode_cmd =
      spat_cmd->add_subcommand("decode", "UPER hex, one MessageFrame per line (bare or IEEE 1609.2), to JSON lines");
  c.spat_decode_cmd->add_option("file", c.spat_input, "file of hex lines ('-': standard input)");
  spat_cmd->require_subcommand(1);

  auto* op_cmd = c.op_cmd =
      app.add_subcommand("operator", "ask the actuator unit to engage or to reset a latched fault");
  op_cmd->add_option("action", c.op.action, "engage | reset")->required()->check(CLI::IsMember({"engage", "reset"}));
  op_cmd->add_option("--domain", c.op.domain, "DDS domain of the running stack")->required()->check(CLI::Range(0, 232));
  op_cmd->add_option("--timeout-s", c.op.timeout_s, "how long to wait for the actuator unit")->capture_default_str();
  op_cmd->add_option("--name", c.op.name, "who asks (logged by the actuator unit)");
}

void add_experiment_and_report_commands(CLI::App& app, Commands& c) {
  vil::front::ExperimentArgs& exp = c.experiment;
  auto* exp_cmd = c.experiment_cmd =
      app.add_subcommand("experiment", "the paper's experiment: every strategy on the same traffic seeds");
  exp_cmd->add_option("--config", c.experiment_config, "the experiment's YAML; each flag below overrides its key")
      ->capture_default_str();
  exp_cmd->add_option("--runs", exp.runs, "traffic seeds per strategy")->check(vil::node::positive_number());
  exp_cmd->add_option("--first-seed", exp.first_seed, "seeds first-seed .. first-seed + runs - 1")
      ->check(vil::node::non_negative_number());
  exp_cmd->add_option("--strategies", exp.strategies, "the first is the reference for the improvement")
      ->delimiter(',')
      ->check(CLI::IsMember(vil::front::kExperimentStrategies));
  exp_cmd
      ->add_option("--demand-scale", exp.demand_scales,
                   "run every strategy at each of these scales of the scenario's demand (SUMO's --scale), "
                   "for example 0.4,0.6,0.8,1")
      ->delimiter(',')
      ->check(CLI::Range(vil::twin::kMinDemandScale, vil::twin::kMaxDemandScale));
  exp_cmd->add_option("--scenario", exp.scenario, "scenario YAML (default: the twin's configured scenario)");
  exp_cmd->add_option("--planner-config", exp.planner_config,
                      "the planner YAML of every run: its strategy weights (default: config/planner.yaml)");
  exp_cmd->add_option("--record", exp.dir, "keep every run's recording, summary and log in this folder");
  exp_cmd->add_option("--json", exp.json, "write the table as JSON here too");
  exp_cmd->add_flag("--measure-only", exp.measure_only,
                    "measure the runs already recorded in --record DIR again, without running them");
  exp_cmd->add_option("--jobs", exp.jobs, "runs at a time")->check(CLI::Range(1, 16));
  exp_cmd->add_option("--cpu-per-run", exp.cpu_per_run,
                      "true: each of the --jobs runs on CPUs of its own; false: every run on any CPU");
  exp_cmd
      ->add_option("--first-domain", exp.first_domain,
                   "runs take free DDS domains of first-domain to first-domain + 79 (at most 232)")
      ->check(CLI::Range(0, 232));
  exp_cmd->add_option("--duration-s", exp.duration_s, "simulated seconds at most per run (each ends at its route end)")
      ->check(vil::node::positive_number());
  exp_cmd->add_option("--report", exp.report, "the HTML report's folder (figures and tables; default DIR/report)");
  exp_cmd->add_flag("--no-report", exp.no_report, "no HTML report");
  exp_cmd->add_option("--executor", exp.executor, "local: runs as child processes here; slurm: one Slurm job array")
      ->check(CLI::IsMember({"local", "slurm"}));
  exp_cmd->add_option("--partition", exp.slurm.partition, "slurm: the partition (default: the cluster's)");
  exp_cmd->add_option("--time-limit", exp.slurm.time_limit, "slurm: each task's time limit, as sbatch --time takes it");
  exp_cmd->add_option("--cpus-per-task", exp.slurm.cpus_per_task, "slurm: CPUs of each task (one run)")
      ->check(CLI::Range(1, 256));
  exp_cmd->add_option("--sbatch-option", exp.slurm.sbatch_options, "slurm: passed to sbatch as it is (repeatable)")
      ->allow_extra_args(false);
  exp_cmd->add_option("--collect", exp.collect_dir,
                      "slurm: make the table of the array recorded in this folder, without running anything");
  exp_cmd->add_option("--resume", exp.resume_dir,
                      "slurm: resubmit the runs of this folder's array that failed or left no figures, then "
                      "make its table");

  auto* task_cmd = c.task_cmd =
      app.add_subcommand("experiment-task", "one task of an experiment's Slurm array (what DIR/slurm/task.sh runs)");
  task_cmd->add_option("dir", c.task_dir, "the experiment folder")->required();
  task_cmd->add_option("index", c.task_index, "the task's index ($SLURM_ARRAY_TASK_ID)")
      ->required()
      ->check(vil::node::non_negative_number());

  auto* report_cmd = c.report_cmd =
      app.add_subcommand("report", "the HTML report of an experiment recorded with --record DIR");
  report_cmd->add_option("dir", c.report.dir, "the experiment's --record folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  report_cmd->add_option("--out", c.report.out, "where the page and figures go (default DIR/report)");
  report_cmd->add_option("--command", c.report.command, "the command that made the runs, shown on the page")
      ->capture_default_str();
}

void add_drill_and_policy_commands(CLI::App& app, Commands& c) {
  auto* drill_cmd = c.drill_cmd =
      app.add_subcommand("drill", "fault-injection drills: start the stack, inject, judge the response");
  drill_cmd->add_option("names", c.drill.names, "drills to run (vil drill --list shows the catalogue)");
  drill_cmd->add_flag("--all", c.drill.all, "every drill of the catalogue");
  drill_cmd->add_flag("--list", c.drill.list, "print the catalogue");
  drill_cmd->add_option("--dir", c.drill.dir, "keep recordings, summaries and logs here (default: a new /tmp folder)");
  drill_cmd->add_option("--json", c.drill.json, "write the verdicts as JSON here");

  c.policy_cmd = app.add_subcommand(
      "security-policy", "write the DDS Security governance and permissions documents derived from the topic table");
  c.policy_cmd->add_option("--out", c.policy_dir, "folder for governance.xml and permissions.xml")->required();
}

void add_latency_command(CLI::App& app, Commands& c) {
  vil::front::LatencyArgs& lat = c.latency;
  auto* lat_cmd = c.latency_cmd =
      app.add_subcommand("latency", "measure per-topic latency, the end-to-end chain and loop jitter");
  lat_cmd->add_option("--duration-s", lat.duration_s, "how long the stack runs")
      ->check(vil::node::positive_number())
      ->capture_default_str();
  lat_cmd
      ->add_option("--baseline-s", lat.baseline_s,
                   "how long each baseline runs beside the stack (default: all of the run after its first 5 s)")
      ->check(CLI::Range(2.0, 600.0));
  lat_cmd
      ->add_option("--scenario", lat.scenario,
                   "the twin's scenario, relative to deploy/ (its route must outlast --duration-s: about 100 s for "
                   "the short one, 700 s for scenarios/default.yaml)")
      ->capture_default_str();
  lat_cmd->add_option("--transport", lat.transport, "one host: shm|udp|default")
      ->check(CLI::IsMember({"default", "shm", "udp"}))
      ->capture_default_str();
  lat_cmd->add_flag("--three-computers", lat.three_computers,
                    "run on the three namespaces of deploy/netns/three_computers.sh (root; DDS over UDP)");
  lat_cmd->add_option("--dir", lat.dir, "metrics, logs and baselines (default: a new /tmp folder)");
  auto* json = lat_cmd->add_option("--json", lat.json, "the report as JSON (default DIR/latency.json)");
  auto* png = lat_cmd->add_option("--png", lat.png, "the histograms (default DIR/latency.png)");
  lat_cmd
      ->add_option("--secure", lat.secure_dir,
                   "measure the stack unsecured (DIR/plain) and then with DDS Security from this PKI "
                   "(deploy/security/make_pki.sh; DIR/secure), and set their figures side by side per topic "
                   "(DIR/security_cost.json)")
      ->check(CLI::ExistingDirectory)
      ->excludes(json)
      ->excludes(png);
  lat_cmd->add_option("--domain", lat.domain, "DDS domain of the stack (the ping-pong uses the next)")
      ->check(CLI::Range(0, 231))
      ->capture_default_str();
  lat_cmd
      ->add_option("--sched-fifo", lat.sched_fifo_priority,
                   "run the stack and the ping-pong SCHED_FIFO at this priority, the actuator unit and cyclictest "
                   "one above it, the twin's SUMO step one below")
      ->check(CLI::Range(1, 98));
}

int cmd_security_policy(const std::string& dir) {
  std::ofstream(dir + "/governance.xml") << vil::dds::governance_xml();
  std::ofstream(dir + "/permissions.xml") << vil::dds::permissions_xml();
  std::ofstream subjects(dir + "/subjects.txt");
  for (const auto& p : vil::dds::security_identities()) subjects << p << " " << vil::dds::security_subject(p) << "\n";
  return subjects ? 0 : 2;
}

// `vil plan` is vil-plan: exec'd with the same arguments.
int cmd_plan(const PlanArgs& a) {
  const std::string path = vil::front::executable_dir() + "/vil-plan";
  std::vector<std::string> all{a.snapshot};
  if (!a.config.empty()) all.insert(all.end(), {"--config", a.config});
  if (a.no_cpu_limit) all.emplace_back("--no-cpu-limit");
  std::vector<char*> argv_plan{const_cast<char*>(path.c_str())};
  for (auto& arg : all) argv_plan.push_back(const_cast<char*>(arg.c_str()));
  argv_plan.push_back(nullptr);
  execv(path.c_str(), argv_plan.data());
  spdlog::error("cannot execute {}", path);
  return 2;
}

int cmd_experiment_from(const Commands& c) {
  auto settings = experiment_settings(c.experiment_config, c.experiment, *c.experiment_cmd);
  if (!settings) {
    spdlog::error("experiment: {}", settings.error().message);
    return 2;
  }
  vil::node::install_stop_signal_handlers();
  return vil::front::cmd_experiment(settings.value());
}

int dispatch(const Commands& c) {
  if (*c.policy_cmd) return cmd_security_policy(c.policy_dir);
  if (*c.experiment_cmd) return cmd_experiment_from(c);
  if (*c.task_cmd) return vil::front::cmd_experiment_task(c.task_dir, c.task_index);
  if (*c.report_cmd) return vil::front::cmd_report(c.report.dir, c.report.out, c.report.command);
  if (*c.op_cmd) return cmd_operator(c.op.action, c.op.domain, c.op.timeout_s, c.op.name);
  if (*c.spat_decode_cmd) return cmd_spat_decode(c.spat_input);
  if (*c.plan_cmd) return cmd_plan(c.plan);
  vil::node::install_stop_signal_handlers();
  if (*c.latency_cmd) return vil::front::cmd_latency(c.latency);
  if (*c.drill_cmd) return vil::front::cmd_drill(c.drill);
  if (*c.run_cmd) return cmd_run(c.run);
  if (*c.record_cmd) return cmd_record(c.record.domain, c.record.output, c.record.mode, c.record.duration_s);
  if (c.dump.snapshot_at >= 0.0) return cmd_snapshot(c.dump.file, c.dump.snapshot_at, c.dump.snapshot_strategy);
  return cmd_dump(c.dump.file, c.dump.topic, c.dump.digest);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vil: run, record and inspect the VIL runtime"};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error");
  Commands commands;
  add_run_command(app, commands);
  add_record_and_dump_commands(app, commands);
  add_plan_spat_and_operator_commands(app, commands);
  add_experiment_and_report_commands(app, commands);
  add_drill_and_policy_commands(app, commands);
  add_latency_command(app, commands);
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil", log_level);
  return dispatch(commands);
}
