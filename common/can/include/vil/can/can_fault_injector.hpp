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
  kSilence,                // the frames are not delivered
  kFrozenCounter,          // the alive counter stops advancing; checksum recomputed, so only the counter is wrong
  kBadChecksum,            // the checksum byte is wrong
  kWrongLength,            // one byte short
  kStuckValues,            // every signal holds its value of the first altered frame; counter and checksum stay valid
  kDelay,                  // delivered `time_ns` late, in order
  kSpacedBadChecksum,      // one frame in every `time_ns` gets a wrong checksum, the first one at once
  kBadCounterThenSilence,  // one frame's alive counter jumps (checksum kept valid), then nothing is delivered
};

std::optional<CanFault> can_fault_from_string(const std::string& name);
const char* to_string(CanFault f);

struct CanFaultPlan {
  CanFault fault = CanFault::kNone;
  std::uint32_t id = 0;      // only frames of this id; 0: every frame
  std::int64_t time_ns = 0;  // kDelay: the delay; kSpacedBadChecksum: the spacing
};

// Pure: frames in, frames out. One injector per direction of the link.
class CanFaultInjector {
 public:
  void set(const CanFaultPlan& plan) { plan_ = plan; }
  const CanFaultPlan& plan() const { return plan_; }
  // Alters or removes the frames the plan names, in place; `now_ns` received
  // now. Delayed frames that fall due are appended, also after the plan changed.
  void apply(std::vector<CanFrame>& frames, std::int64_t now_ns);
  std::uint64_t altered() const { return altered_; }
  std::uint64_t passed() const { return passed_; }
  std::uint64_t delay_overflows() const { return delay_overflows_; }  // dropped: more in flight than held

 private:
  struct HeldFrame {
    CanFrame frame;
    std::int64_t due_ns = 0;
  };
  struct StuckPayload {
    std::uint32_t id = 0;
    bool held = false;
    std::array<std::uint8_t, 8> data{};
  };
  bool alter(CanFrame& f, std::int64_t now_ns);  // false: not delivered now
  void stick(CanFrame& f);
  bool delay(const CanFrame& f, std::int64_t now_ns);
  void release_due(std::vector<CanFrame>& frames, std::int64_t now_ns);

  CanFaultPlan plan_;
  std::uint64_t altered_ = 0, passed_ = 0, delay_overflows_ = 0;
  std::array<std::int16_t, 2048> frozen_counter_{};  // per standard id; 0 = not yet seen, else counter + 1
  std::array<StuckPayload, 16> stuck_{};             // per id, first come
  std::array<HeldFrame, 256> delayed_{};             // ring, in arrival order
  std::size_t delayed_head_ = 0, delayed_count_ = 0;
  std::int64_t last_corrupted_ns_ = -1;
  bool counter_jumped_ = false;
};

}  // namespace vil::can
