#include "vil/metrics/loop_timing.hpp"

#include <cstdlib>

namespace vil::metrics {

void LoopTiming::on_iteration(std::int64_t scheduled_ns, std::int64_t actual_start_ns) {
  const std::int64_t lateness = actual_start_ns - scheduled_ns;
  lateness_.record(lateness);
  if (lateness >= nominal_period_ns_) {
    ++deadline_misses_;
  }
  if (iterations_ > 0) {
    period_jitter_.record(std::llabs((actual_start_ns - last_start_ns_) - nominal_period_ns_));
  }
  last_start_ns_ = actual_start_ns;
  ++iterations_;
}

}  // namespace vil::metrics
