#include "vil/safety/e2e_check.hpp"

namespace vil::safety {

std::optional<std::string> e2e_limits_error(const E2eLimits& l) {
  if (l.window < 1 || l.window > kE2eMaxWindow) {
    return "window " + std::to_string(l.window) + " checks: must be 1 to " + std::to_string(kE2eMaxWindow);
  }
  for (const auto& [name, count] :
       {std::pair{"min_ok_init", l.min_ok_init}, std::pair{"max_error_init", l.max_error_init},
        std::pair{"min_ok_valid", l.min_ok_valid}, std::pair{"max_error_valid", l.max_error_valid},
        std::pair{"min_ok_invalid", l.min_ok_invalid}, std::pair{"max_error_invalid", l.max_error_invalid}}) {
    if (count < 0 || count > l.window) {
      return std::string(name) + " " + std::to_string(count) + ": must be 0 to the window's " +
             std::to_string(l.window) + " checks";
    }
  }
  if (l.min_ok_init < 1 || l.min_ok_invalid < 1) return "min_ok_init and min_ok_invalid must be at least 1";
  return std::nullopt;
}

void E2eCheck::add(E2eStatus status) {
  if (filled_ == limits_.window) {
    const E2eStatus leaving = window_[next_];
    ok_ -= leaving == E2eStatus::kOk ? 1 : 0;
    errors_ -= leaving == E2eStatus::kError ? 1 : 0;
  } else {
    ++filled_;
  }
  window_[next_] = status;
  next_ = (next_ + 1) % limits_.window;
  ok_ += status == E2eStatus::kOk ? 1 : 0;
  errors_ += status == E2eStatus::kError ? 1 : 0;
  errors_total_ += status == E2eStatus::kError ? 1 : 0;
}

E2eState E2eCheck::update(E2eStatus status) {
  if (state_ == E2eState::kNoData) {
    // Only a good message starts the check; errors before it are counted, not kept.
    if (status == E2eStatus::kError) ++errors_total_;
    if (status != E2eStatus::kOk) return state_;
    state_ = E2eState::kInit;
  }
  add(status);
  const auto within = [&](int min_ok, int max_error) { return ok_ >= min_ok && errors_ <= max_error; };
  if (state_ == E2eState::kInit) {
    if (errors_ > limits_.max_error_init) {
      state_ = E2eState::kInvalid;
    } else if (within(limits_.min_ok_init, limits_.max_error_init)) {
      state_ = E2eState::kValid;
    }
  } else if (state_ == E2eState::kValid) {
    if (!within(limits_.min_ok_valid, limits_.max_error_valid)) state_ = E2eState::kInvalid;
  } else if (within(limits_.min_ok_invalid, limits_.max_error_invalid)) {
    state_ = E2eState::kValid;
  }
  return state_;
}

const char* to_string(E2eState s) {
  switch (s) {
    case E2eState::kNoData: return "NODATA";
    case E2eState::kInit: return "INIT";
    case E2eState::kValid: return "VALID";
    case E2eState::kInvalid: return "INVALID";
  }
  return "?";
}

}  // namespace vil::safety
