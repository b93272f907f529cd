#pragma once

#include <cstdint>

namespace vil::core {

// One output per period from an input on another clock (a CAN frame from the
// vehicle): sent at the period's start when the period's input is in, else at
// a retry later in the period, with whatever arrived by then. Without the
// retry the output always goes at the start, fresh or not.
class LateInputRetry {
 public:
  explicit LateInputRetry(bool retry_enabled) : retry_enabled_(retry_enabled) {}

  // At the period's start: true when the output goes now.
  bool at_start(bool input_fresh) {
    pending_ = retry_enabled_ && !input_fresh;
    if (!pending_) ++on_time_;
    return !pending_;
  }
  // At the retry: true when the output goes now (the start held it back).
  bool at_retry() {
    if (!pending_) return false;
    pending_ = false;
    ++retried_;
    return true;
  }

  std::uint64_t on_time() const { return on_time_; }
  std::uint64_t retried() const { return retried_; }

 private:
  bool retry_enabled_;
  bool pending_ = false;
  std::uint64_t on_time_ = 0;
  std::uint64_t retried_ = 0;
};

}  // namespace vil::core
