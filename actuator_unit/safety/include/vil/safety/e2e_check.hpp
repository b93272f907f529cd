#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace vil::safety {

// The end-to-end check of one received message, after the state machine of
// the AUTOSAR E2E protocol: the outcomes of the last `window` checks are
// kept, OK and ERROR outcomes are counted in them, and the counts decide
// whether the message can be trusted.
enum class E2eState : std::uint8_t {
  kNoData,   // nothing usable received yet
  kInit,     // receiving, not yet enough good checks
  kValid,    // trusted
  kInvalid,  // too many errors (or too few good checks) in the window
};

// One check's outcome: one step of the unit's loop.
enum class E2eStatus : std::uint8_t {
  kOk,         // a good message arrived
  kError,      // a bad one arrived, or none within its timeout
  kNoNewData,  // none arrived, and none was due yet: counted neither way
};

struct E2eLimits {
  int window{};  // checks kept
  int min_ok_init{}, max_error_init{};
  int min_ok_valid{}, max_error_valid{};
  int min_ok_invalid{}, max_error_invalid{};
};

constexpr int kE2eMaxWindow = 1024;

// Why `limits` cannot work (a count beyond the window, say), or none.
std::optional<std::string> e2e_limits_error(const E2eLimits& limits);

class E2eCheck {
 public:
  explicit E2eCheck(const E2eLimits& limits) : limits_(limits) {}
  E2eState update(E2eStatus status);
  E2eState state() const { return state_; }
  int ok_count() const { return ok_; }
  int error_count() const { return errors_; }
  std::uint64_t errors_total() const { return errors_total_; }

 private:
  void add(E2eStatus status);

  E2eLimits limits_;
  std::array<E2eStatus, kE2eMaxWindow> window_{};
  int next_ = 0, filled_ = 0;
  int ok_ = 0, errors_ = 0;
  std::uint64_t errors_total_ = 0;
  E2eState state_ = E2eState::kNoData;
};

const char* to_string(E2eState s);

}  // namespace vil::safety
