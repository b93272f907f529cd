#include "vil/can/can_fault_injector.hpp"

#include <algorithm>
#include <cstring>

#include "vil/can/signal_codec.hpp"
#include "vil_dbc.hpp"

namespace vil::can {
namespace {

const SignalSpec* find_signal(std::uint32_t id, const char* name) {
  for (const auto& m : dbc::kMessages) {
    if (m.id != id) continue;
    for (int i = 0; i < m.signal_count; ++i) {
      if (std::strcmp(m.signals[i].name, name) == 0) return &m.signals[i];
    }
  }
  return nullptr;
}

}  // namespace

std::optional<CanFault> can_fault_from_string(const std::string& name) {
  for (auto f :
       {CanFault::kNone, CanFault::kSilence, CanFault::kFrozenCounter, CanFault::kBadChecksum, CanFault::kWrongLength,
        CanFault::kStuckValues, CanFault::kDelay, CanFault::kSpacedBadChecksum, CanFault::kBadCounterThenSilence}) {
    if (name == to_string(f)) return f;
  }
  return std::nullopt;
}

const char* to_string(CanFault f) {
  switch (f) {
    case CanFault::kNone: return "none";
    case CanFault::kSilence: return "silence";
    case CanFault::kFrozenCounter: return "frozen_counter";
    case CanFault::kBadChecksum: return "bad_checksum";
    case CanFault::kWrongLength: return "wrong_length";
    case CanFault::kStuckValues: return "stuck_values";
    case CanFault::kDelay: return "delay";
    case CanFault::kSpacedBadChecksum: return "spaced_bad_checksum";
    case CanFault::kBadCounterThenSilence: return "bad_counter_then_silence";
  }
  return "?";
}

void CanFaultInjector::apply(std::vector<CanFrame>& frames, std::int64_t now_ns) {
  auto keep = frames.begin();
  for (auto& f : frames) {
    const bool targeted = plan_.fault != CanFault::kNone && (plan_.id == 0 || plan_.id == f.id);
    if (!targeted) {
      ++passed_;
      *keep++ = f;
      continue;
    }
    ++altered_;
    if (alter(f, now_ns)) *keep++ = f;
  }
  frames.erase(keep, frames.end());
  release_due(frames, now_ns);
}

void CanFaultInjector::release_due(std::vector<CanFrame>& frames, std::int64_t now_ns) {
  while (delayed_count_ > 0 && delayed_[delayed_head_].due_ns <= now_ns) {
    frames.push_back(delayed_[delayed_head_].frame);
    delayed_head_ = (delayed_head_ + 1) % delayed_.size();
    --delayed_count_;
  }
}

void CanFaultInjector::stick(CanFrame& f) {
  auto held = std::find_if(stuck_.begin(), stuck_.end(), [&](const StuckPayload& s) { return s.held && s.id == f.id; });
  if (held == stuck_.end()) {
    auto free = std::find_if(stuck_.begin(), stuck_.end(), [](const StuckPayload& s) { return !s.held; });
    if (free != stuck_.end()) *free = {f.id, true, f.data};  // the value the signals stick at
    return;                                                  // (more ids than slots: those pass unaltered)
  }
  const SignalSpec* counter = find_signal(f.id, "Counter");
  const SignalSpec* checksum = find_signal(f.id, "Checksum");
  const auto live_counter = counter != nullptr ? unpack_signal(*counter, f) : 0;
  f.data = held->data;
  if (counter != nullptr) (void)pack_signal(*counter, live_counter, f);
  if (checksum != nullptr) (void)pack_signal(*checksum, frame_checksum(f), f);
}

bool CanFaultInjector::delay(const CanFrame& f, std::int64_t now_ns) {
  if (delayed_count_ == delayed_.size()) {
    ++delay_overflows_;
    return false;
  }
  delayed_[(delayed_head_ + delayed_count_) % delayed_.size()] = {f, now_ns + plan_.time_ns};
  ++delayed_count_;
  return false;
}

bool CanFaultInjector::alter(CanFrame& f, std::int64_t now_ns) {
  const SignalSpec* checksum = find_signal(f.id, "Checksum");
  const auto corrupt_checksum = [&] {
    if (checksum == nullptr) return;
    const auto good = static_cast<std::uint8_t>(unpack_signal(*checksum, f));
    (void)pack_signal(*checksum, static_cast<std::uint8_t>(good ^ 0x5A), f);
  };
  switch (plan_.fault) {
    case CanFault::kNone: return true;
    case CanFault::kSilence: return false;
    case CanFault::kWrongLength: f.dlc = static_cast<std::uint8_t>(std::max(0, f.dlc - 1)); return true;
    case CanFault::kBadChecksum: corrupt_checksum(); return true;
    case CanFault::kSpacedBadChecksum:
      if (last_corrupted_ns_ < 0 || now_ns - last_corrupted_ns_ >= plan_.time_ns) {
        last_corrupted_ns_ = now_ns;
        corrupt_checksum();
      }
      return true;
    case CanFault::kBadCounterThenSilence: {
      if (counter_jumped_) return false;
      counter_jumped_ = true;
      const SignalSpec* counter = find_signal(f.id, "Counter");
      if (counter != nullptr) (void)pack_signal(*counter, (static_cast<int>(unpack_signal(*counter, f)) + 5) & 0x0F, f);
      if (checksum != nullptr) (void)pack_signal(*checksum, frame_checksum(f), f);
      return true;
    }
    case CanFault::kFrozenCounter: {
      const SignalSpec* counter = find_signal(f.id, "Counter");
      if (counter == nullptr || f.id >= frozen_counter_.size()) return true;
      auto& frozen = frozen_counter_[f.id];
      if (frozen == 0) frozen = static_cast<std::int16_t>(unpack_signal(*counter, f) + 1);
      (void)pack_signal(*counter, frozen - 1, f);
      if (checksum != nullptr) (void)pack_signal(*checksum, frame_checksum(f), f);
      return true;
    }
    case CanFault::kStuckValues: stick(f); return true;
    case CanFault::kDelay: return delay(f, now_ns);
  }
  return true;
}

}  // namespace vil::can
