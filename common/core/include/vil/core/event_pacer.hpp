#pragma once

#include <cstdint>

namespace vil::core {

// Paces a task that runs on an event (a sample's arrival) rather than on its
// own clock: at most once per min_interval_ns, and from the clock only when
// no event ran it for fallback_ns (the event source went quiet).
class EventPacer {
 public:
  EventPacer(std::int64_t min_interval_ns, std::int64_t fallback_ns)
      : min_interval_ns_(min_interval_ns), fallback_ns_(fallback_ns) {}

  // True when the task should run now, on an event.
  bool on_event(std::int64_t now_ns) { return take(now_ns, min_interval_ns_, event_runs_); }
  // True when the task should run now, from its clock.
  bool on_clock(std::int64_t now_ns) { return take(now_ns, fallback_ns_, clock_runs_); }

  std::uint64_t event_runs() const { return event_runs_; }
  std::uint64_t clock_runs() const { return clock_runs_; }

 private:
  bool take(std::int64_t now_ns, std::int64_t gap_ns, std::uint64_t& runs) {
    if (has_run_ && now_ns - last_run_ns_ < gap_ns) {
      return false;
    }
    has_run_ = true;
    last_run_ns_ = now_ns;
    ++runs;
    return true;
  }

  std::int64_t min_interval_ns_;
  std::int64_t fallback_ns_;
  std::int64_t last_run_ns_ = 0;
  bool has_run_ = false;
  std::uint64_t event_runs_ = 0;
  std::uint64_t clock_runs_ = 0;
};

}  // namespace vil::core
