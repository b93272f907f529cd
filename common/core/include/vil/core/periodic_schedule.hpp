#pragma once

#include <cstdint>

namespace vil::core {

// Decides when a periodic task is due, from plain times. Used identically by
// the real-time loop and the lockstep tick handler, so both modes run a task
// at the same instants.
class PeriodicSchedule {
 public:
  PeriodicSchedule(std::int64_t period_ns, std::int64_t first_due_ns)
      : period_ns_(period_ns), next_due_ns_(first_due_ns) {}

  std::int64_t period_ns() const { return period_ns_; }
  std::int64_t next_due_ns() const { return next_due_ns_; }
  bool is_due(std::int64_t now_ns) const { return now_ns >= next_due_ns_; }

  // Moves every later period by delay_ns (a task locking its phase to an outside clock).
  void delay(std::int64_t delay_ns) { next_due_ns_ += delay_ns; }

  // Marks the task run at now_ns; returns how many whole periods were skipped (overruns).
  std::int64_t mark_run(std::int64_t now_ns) {
    std::int64_t skipped = 0;
    next_due_ns_ += period_ns_;
    while (next_due_ns_ <= now_ns) {
      next_due_ns_ += period_ns_;
      ++skipped;
    }
    return skipped;
  }

 private:
  std::int64_t period_ns_;
  std::int64_t next_due_ns_;
};

// The first multiple of grid_ns at or after t_ns (t_ns itself when grid_ns <= 0).
inline std::int64_t align_up_ns(std::int64_t t_ns, std::int64_t grid_ns) {
  if (grid_ns <= 0) return t_ns;
  const std::int64_t rest = t_ns % grid_ns;
  return rest == 0 ? t_ns : t_ns + (grid_ns - rest);
}

}  // namespace vil::core
