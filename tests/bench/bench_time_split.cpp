// Where a lockstep run's time goes (issue 7): one `vil run` of the short
// scenario per iteration, reporting the CPU seconds of each process (from
// the supervisor's wait4 accounting) and the wall time, as counters.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "cpu_split.hpp"

namespace {

constexpr double kSimulatedS = 60.0;

std::string run_and_capture(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  pclose(pipe);
  return out;
}

void BM_LockstepRunTimeSplit(benchmark::State& state) {
  const std::string command = std::string(VIL_BIN_DIR) +
                              "/vil run --mode lockstep --scenario scenarios/short.yaml --strategy proposed "
                              "--duration-s " +
                              std::to_string(kSimulatedS) + " --domain 97 2>&1";
  for (auto _ : state) {
    const std::string out = run_and_capture(command);
    const auto split = vil::front::parse_cpu_split(out);
    if (split.empty()) {
      state.SkipWithError(("no CPU split in vil run's output: " + out.substr(0, 2000)).c_str());
      return;
    }
    for (const auto& [name, value] : split) {
      state.counters[name == "wall_s" ? "wall_s" : name + "_cpu_s"] = value;
      if (name == "wall_s") state.counters["real_time_factor"] = kSimulatedS / value;
    }
  }
}
BENCHMARK(BM_LockstepRunTimeSplit)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
