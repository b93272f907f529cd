#include "slurm_executor.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "domain_pick.hpp"
#include "supervisor.hpp"
#include "vil/artifacts/json_file.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_runtime.hpp"

namespace vil::front {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SlurmTask, strategy, seed, demand_scale, stem, run_args)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SlurmArray, vil, first_domain, domain_count, strategies, demand_scales, runs,
                                   first_seed, tasks, job_ids)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TaskOutcome, exit_code, how, wall_s, host, domain)

namespace {

constexpr double kQueuePollS = 2.0;

std::string slurm_dir(const std::string& dir) {
  return dir + "/slurm";
}
std::string task_script_path(const std::string& dir) {
  return slurm_dir(dir) + "/task.sh";
}

// The program's absolute path by PATH, or empty.
std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    const std::string candidate = (d.empty() ? "." : d) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

struct Answer {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

core::Result<Answer> run_program(const std::string& program, const std::vector<std::string>& args,
                                 const std::string& scratch) {
  const std::string path = find_on_path(program);
  if (path.empty()) {
    return core::make_error(program +
                            " is not on PATH: run on a machine of the cluster that has Slurm's client commands "
                            "(Debian: slurm-client), or use --executor local");
  }
  Supervisor sup(executable_dir());
  if (!sup.start({path, args, scratch, "", {}, {}})) return core::make_error("cannot start " + path);
  sup.wait_all();
  std::ifstream in(scratch);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(scratch);
  return Answer{sup.children().front().exit_code, text};
}

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

core::Status write_task_script(const std::string& dir, const std::string& vil) {
  const std::string path = task_script_path(dir);
  {
    std::ofstream out(path);
    out << "#!/bin/sh\n"
        << "# One task of a vil experiment's Slurm array (vil experiment --executor slurm): its run of\n"
        << "# " << slurm_array_path(dir) << " by the task index.\n"
        << "exec " << shell_quoted(vil) << " experiment-task " << shell_quoted(dir) << " \"$SLURM_ARRAY_TASK_ID\"\n";
    if (!out.flush()) return core::make_error("cannot write " + path);
  }
  std::error_code e;
  std::filesystem::permissions(path,
                               std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                                   std::filesystem::perms::group_exec | std::filesystem::perms::others_read |
                                   std::filesystem::perms::others_exec,
                               e);
  if (e) return core::make_error("cannot make " + path + " executable: " + e.message());
  return core::Ok{};
}

struct Progress {
  int done = 0, failed = 0;
  bool operator!=(const Progress& o) const { return done != o.done || failed != o.failed; }
};

Progress outcomes(const SlurmArray& a, const std::vector<std::size_t>& indices) {
  Progress p;
  for (const auto i : indices) {
    if (auto o = read_task_outcome(a.tasks[i].stem)) {
      ++p.done;
      p.failed += o.value().exit_code != 0 ? 1 : 0;
    }
  }
  return p;
}

core::Result<QueueCounts> queue_of(const std::string& job_id, const std::string& scratch) {
  auto answer = run_program("squeue", {"-h", "-r", "-j", job_id, "-o", "%T"}, scratch);
  if (!answer) return answer.error();
  // Once the job has left the controller's memory, squeue no longer knows its id.
  if (answer.value().exit_code != 0) {
    if (answer.value().output.find("Invalid job id") != std::string::npos) return QueueCounts{};
    return core::make_error("squeue -j " + job_id + " failed: " + answer.value().output);
  }
  return parse_squeue_states(answer.value().output);
}

}  // namespace

std::string slurm_array_path(const std::string& dir) {
  return slurm_dir(dir) + "/array.json";
}
std::string task_outcome_path(const std::string& stem) {
  return stem + ".task.json";
}

core::Status write_slurm_array(const std::string& dir, const SlurmArray& a) {
  std::error_code made;
  std::filesystem::create_directories(slurm_dir(dir), made);
  if (made) return core::make_error("cannot create " + slurm_dir(dir) + ": " + made.message());
  return artifacts::write_json_file(slurm_array_path(dir), nlohmann::json(a));
}

core::Result<SlurmArray> read_slurm_array(const std::string& dir) {
  return artifacts::read_json_file<SlurmArray>(slurm_array_path(dir), "Slurm array");
}

core::Status write_task_outcome(const std::string& stem, const TaskOutcome& o) {
  return artifacts::write_json_file(task_outcome_path(stem), nlohmann::json(o));
}

core::Result<TaskOutcome> read_task_outcome(const std::string& stem) {
  return artifacts::read_json_file<TaskOutcome>(task_outcome_path(stem), "task outcome");
}

std::string array_spec(const std::vector<std::size_t>& indices) {
  std::string out;
  for (std::size_t k = 0; k < indices.size();) {
    std::size_t last = k;
    while (last + 1 < indices.size() && indices[last + 1] == indices[last] + 1) ++last;
    if (!out.empty()) out += ",";
    out += std::to_string(indices[k]);
    if (last > k) out += "-" + std::to_string(indices[last]);
    k = last + 1;
  }
  return out;
}

std::vector<std::string> sbatch_args(const SlurmOptions& o, const std::string& dir,
                                     const std::vector<std::size_t>& indices) {
  std::vector<std::string> a{"--parsable", "--job-name=vil-experiment", "--array=" + array_spec(indices),
                             "--cpus-per-task=" + std::to_string(o.cpus_per_task),
                             "--output=" + slurm_dir(dir) + "/task-%a.out"};
  if (!o.partition.empty()) a.push_back("--partition=" + o.partition);
  if (!o.time_limit.empty()) a.push_back("--time=" + o.time_limit);
  a.insert(a.end(), o.sbatch_options.begin(), o.sbatch_options.end());
  a.push_back(task_script_path(dir));
  return a;
}

core::Result<std::string> parse_sbatch_job_id(const std::string& answer) {
  const std::string first_line = answer.substr(0, answer.find('\n'));
  const std::string id = first_line.substr(0, first_line.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    return core::make_error("sbatch --parsable answered '" + first_line + "', not a job id");
  }
  return id;
}

QueueCounts parse_squeue_states(const std::string& text) {
  QueueCounts c;
  std::istringstream lines(text);
  for (std::string state; lines >> state;) {
    if (state == "PENDING") {
      ++c.pending;
    } else if (state == "RUNNING" || state == "COMPLETING" || state == "CONFIGURING") {
      ++c.running;
    } else {
      ++c.other;
    }
  }
  return c;
}

core::Status submit_and_wait(const SlurmOptions& o, const std::string& dir, SlurmArray& a,
                             const std::vector<std::size_t>& indices) {
  if (auto ok = write_task_script(dir, a.vil); !ok) return ok;
  for (const auto i : indices) std::filesystem::remove(task_outcome_path(a.tasks[i].stem));
  const std::string scratch = slurm_dir(dir) + "/.answer";
  auto submitted = run_program("sbatch", sbatch_args(o, dir, indices), scratch);
  if (!submitted) return submitted.error();
  if (submitted.value().exit_code != 0) {
    return core::make_error("sbatch refused the array (exit " + std::to_string(submitted.value().exit_code) +
                            "): " + submitted.value().output);
  }
  auto job = parse_sbatch_job_id(submitted.value().output);
  if (!job) return job.error();
  a.job_ids.push_back(job.value());
  if (auto ok = write_slurm_array(dir, a); !ok) return ok;
  std::cout << "experiment: Slurm job " << job.value() << ", " << indices.size() << " tasks (array "
            << array_spec(indices) << "), logs in " << slurm_dir(dir) << std::endl;
  Progress shown{-1, -1};
  while (!node::stop_requested()) {
    auto queue = queue_of(job.value(), scratch);
    if (!queue) return queue.error();
    const Progress now = outcomes(a, indices);
    if (now != shown || queue.value().total() == 0) {
      std::cout << "slurm job " << job.value() << ": " << now.done << " of " << indices.size() << " done ("
                << now.failed << " failed), " << queue.value().running << " running, " << queue.value().pending
                << " pending" << std::endl;
      shown = now;
    }
    if (queue.value().total() == 0) return core::Ok{};
    std::this_thread::sleep_for(std::chrono::duration<double>(kQueuePollS));
  }
  (void)run_program("scancel", {job.value()}, scratch);
  return core::make_error("interrupted: Slurm job " + job.value() + " cancelled");
}

int cmd_experiment_task(const std::string& dir, int index) {
  auto array = read_slurm_array(dir);
  if (!array) {
    spdlog::error("experiment-task: {}", array.error().message);
    return 2;
  }
  const auto& a = array.value();
  if (index < 0 || static_cast<std::size_t>(index) >= a.tasks.size()) {
    spdlog::error("experiment-task: index {} is not a task of {} (0 to {})", index, slurm_array_path(dir),
                  a.tasks.size() - 1);
    return 2;
  }
  const SlurmTask& t = a.tasks[static_cast<std::size_t>(index)];
  const auto domain =
      pick_free_domain(a.first_domain, a.domain_count, index % a.domain_count, {}, domain_in_use_on_host);
  if (!domain) {
    spdlog::error("experiment-task: every DDS domain of {}-{} is in use on this node", a.first_domain,
                  a.first_domain + a.domain_count - 1);
    return 2;
  }
  std::vector<std::string> args = t.run_args;
  args.insert(args.end(), {"--domain", std::to_string(*domain)});
  std::filesystem::remove(t.stem + ".db");
  const auto t0 = std::chrono::steady_clock::now();
  Supervisor sup(executable_dir());
  if (!sup.start({a.vil, args, t.stem + ".log", "", {}, {}})) {
    spdlog::error("experiment-task: cannot start {}", a.vil);
    return 2;
  }
  sup.wait_all();
  const auto& child = sup.children().front();
  char host[256] = {};
  (void)::gethostname(host, sizeof(host) - 1);
  const TaskOutcome outcome{child.exit_code, child.how,
                            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), host,
                            *domain};
  if (auto ok = write_task_outcome(t.stem, outcome); !ok) {
    spdlog::error("experiment-task: {}", ok.error().message);
    return 2;
  }
  std::cout << "task " << index << " (" << t.strategy << " seed " << t.seed << ") on " << host << ", domain " << *domain
            << ": " << child.how << std::endl;
  return child.exit_code;
}

}  // namespace vil::front
