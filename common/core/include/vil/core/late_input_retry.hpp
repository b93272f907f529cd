#pragma once

#include <cstdint>

namespace vil::core {

// One output per period from an input on another clock (a CAN frame from the
// vehicle): sent at the period's start when the period's input is in, else at
// the first of the retries later in the period that finds it, or at the last
// retry with whatever arrived by then. Without retries the output always goes
// at the start, fresh or not.
class LateInputRetry {
 public:
  explicit LateInputRetry(bool retry_enabled) : retry_enabled_(retry_enabled) {}

  // At the period's start: true when the output goes now.
  bool at_start(bool input_fresh) {
    pending_ = retry_enabled_ && !input_fresh;
    if (!pending_) ++on_time_;
    return !pending_;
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
  bool pending_ = false;
  std::uint64_t on_time_ = 0;
  std::uint64_t retried_ = 0;
  std::uint64_t stale_ = 0;
};

}  // namespace vil::core
