#pragma once

#include <cstdint>

namespace vil::core {

// One output per period from an input on another clock (a CAN frame from the
// vehicle): sent at the period's start when the period's input is in, else at
// the first of the retries later in the period that finds it, or at the last
// retry with whatever arrived by then. Without retries the output always goes
// at the start, fresh or not.
//
// When the input is late in at least late_periods_to_shift of a window of
// window_periods, its clock is about in phase with the period's start, and
// jitter puts it on either side: phase_shift_advised() then says so once,
// for the caller to delay its periods.
class LateInputRetry {
 public:
  explicit LateInputRetry(bool retry_enabled, int window_periods = 100, int late_periods_to_shift = 10)
      : retry_enabled_(retry_enabled), window_periods_(window_periods), late_periods_to_shift_(late_periods_to_shift) {}

  // At the period's start: true when the output goes now.
  bool at_start(bool input_fresh) {
    pending_ = retry_enabled_ && !input_fresh;
    late_in_window_ += pending_ ? 1 : 0;
    if (++periods_in_window_ == window_periods_) {
      shift_advised_ = late_in_window_ >= late_periods_to_shift_;
      periods_in_window_ = late_in_window_ = 0;
    }
    if (!pending_) ++on_time_;
    return !pending_;
  }
  // True once at the end of a window with too many late inputs.
  bool phase_shift_advised() {
    const bool advised = shift_advised_;
    shift_advised_ = false;
    return advised;
  }
  // At a retry: true when the output goes now (the start held it back, and
  // the input is in or this is the period's last retry).
  bool at_retry(bool input_fresh, bool last_retry) {
    if (!pending_ || (!input_fresh && !last_retry)) return false;
    pending_ = false;
    ++(input_fresh ? retried_ : stale_);
    return true;
  }

  // The start held the output back and no retry has sent it yet.
  bool pending() const { return pending_; }
  std::uint64_t on_time() const { return on_time_; }
  // Outputs a retry sent with the period's input, and without it.
  std::uint64_t retried() const { return retried_; }
  std::uint64_t stale() const { return stale_; }

 private:
  bool retry_enabled_;
  int window_periods_;
  int late_periods_to_shift_;
  int periods_in_window_ = 0;
  int late_in_window_ = 0;
  bool shift_advised_ = false;
  bool pending_ = false;
  std::uint64_t on_time_ = 0;
  std::uint64_t retried_ = 0;
  std::uint64_t stale_ = 0;
};

}  // namespace vil::core
