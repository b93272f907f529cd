#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vil/can/frame.hpp"

namespace vil::can {

// Faults an injector placed on the bus can cause, as a drill asks for them.
// Every alteration goes through the DBC's signal tables; nothing is hand-packed.
enum class CanFault {
  kNone,
  kSilence,        // the frames are not delivered
  kFrozenCounter,  // the alive counter stops advancing; checksum recomputed, so only the counter is wrong
  kBadChecksum,    // the checksum byte is wrong
  kWrongLength,    // one byte short
};

std::optional<CanFault> can_fault_from_string(const std::string& name);
const char* to_string(CanFault f);

struct CanFaultPlan {
  CanFault fault = CanFault::kNone;
  std::uint32_t id = 0;  // only frames of this id; 0: every frame
};

// Pure: frames in, frames out. One injector per direction of the link.
class CanFaultInjector {
 public:
  void set(const CanFaultPlan& plan) { plan_ = plan; }
  const CanFaultPlan& plan() const { return plan_; }
  // Alters or removes the frames the plan names, in place.
  void apply(std::vector<CanFrame>& frames);
  std::uint64_t altered() const { return altered_; }
  std::uint64_t passed() const { return passed_; }

 private:
  bool alter(CanFrame& f);  // false: drop the frame

  CanFaultPlan plan_;
  std::uint64_t altered_ = 0, passed_ = 0;
  std::array<std::int16_t, 2048> frozen_counter_{};  // per standard id; 0 = not yet seen, else counter + 1
};

}  // namespace vil::can
