#pragma once

#include <atomic>
#include <cstdint>

namespace vil::core {

constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

constexpr double ns_to_s(std::int64_t ns) {
  return static_cast<double>(ns) * 1e-9;
}
constexpr std::int64_t s_to_ns(double s) {
  return static_cast<std::int64_t>(s * 1e9);
}

// The one source of time for every algorithm and node. Nothing else reads a system clock.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_ns() const = 0;
  // True when time advances only by explicit steps (lockstep simulation).
  virtual bool is_simulated() const = 0;
};

// Real time: the host's monotonic clock (CLOCK_MONOTONIC, shared by all processes on one host).
class SteadyClock final : public Clock {
 public:
  std::int64_t now_ns() const override;
  bool is_simulated() const override { return false; }
};

// UTC wall time (CLOCK_REALTIME), nanoseconds since the Unix epoch: for
// what is stamped in UTC on the air (J2735 SPaT). May jump; never for loop timing.
class UtcClock final : public Clock {
 public:
  std::int64_t now_ns() const override;
  bool is_simulated() const override { return false; }
};

// Lockstep simulation: time is whatever the time master's last tick said.
class LockstepClock final : public Clock {
 public:
  std::int64_t now_ns() const override { return now_ns_.load(std::memory_order_acquire); }
  bool is_simulated() const override { return true; }
  void set_ns(std::int64_t t_ns) { now_ns_.store(t_ns, std::memory_order_release); }

 private:
  std::atomic<std::int64_t> now_ns_{0};
};

}  // namespace vil::core
