#pragma once

#include <cstdint>

namespace vil::actuator {

// Until the fail-safe state machine (issue 5) exists, the actuator unit only
// judges whether the command stream is usable: INIT (nothing valid yet or
// stream lost) and READY (a fresh, finite, in-envelope command).
enum class MonitorState { kInit, kReady };

enum class CommandVerdict { kAccepted, kNotFinite, kOutOfEnvelope, kStale };

struct CommandEnvelope {
  double accel_min_mps2 = -8.0;
  double accel_max_mps2 = 4.0;
  double curvature_abs_max_1pm = 0.2;
  std::int64_t timeout_ns = 200'000'000;
};

struct CommandSample {
  double accel_mps2 = 0.0;
  double curvature_1pm = 0.0;
  std::int64_t source_stamp_ns = 0;
};

class CommandMonitor {
 public:
  explicit CommandMonitor(const CommandEnvelope& envelope) : envelope_(envelope) {}

  CommandVerdict on_command(const CommandSample& command, std::int64_t now_ns);
  // Re-evaluates freshness; returns true when the state changed.
  bool update(std::int64_t now_ns);

  MonitorState state() const { return state_; }
  const char* reason() const { return reason_; }
  std::int64_t command_age_ns(std::int64_t now_ns) const { return have_command_ ? now_ns - last_accepted_ns_ : -1; }
  const CommandSample& last_command() const { return last_; }

 private:
  CommandEnvelope envelope_;
  MonitorState state_ = MonitorState::kInit;
  const char* reason_ = "no command received";
  bool have_command_ = false;
  std::int64_t last_accepted_ns_ = 0;
  CommandSample last_{};
};

}  // namespace vil::actuator
