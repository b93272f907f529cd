#include "vil/can/signal_codec.hpp"

#include <cmath>

namespace vil::can {

const char* to_string(CodecError e) {
  switch (e) {
    case CodecError::kOk: return "ok";
    case CodecError::kWrongId: return "wrong frame id";
    case CodecError::kWrongLength: return "wrong length";
    case CodecError::kBadChecksum: return "bad checksum";
    case CodecError::kBadCounter: return "bad alive counter";
    case CodecError::kOutOfRange: return "value out of range";
    case CodecError::kNotFinite: return "value not finite";
  }
  return "?";
}

namespace {

std::uint64_t frame_bits(const CanFrame& f) {
  std::uint64_t bits = 0;
  for (int i = 7; i >= 0; --i) {
    bits = (bits << 8) | f.data[static_cast<std::size_t>(i)];
  }
  return bits;
}

void store_bits(CanFrame& f, std::uint64_t bits) {
  for (std::size_t i = 0; i < 8; ++i) {
    f.data[i] = static_cast<std::uint8_t>(bits >> (8 * i));
  }
}

}  // namespace

CodecResult pack_signal(const SignalSpec& s, double physical, CanFrame& frame) {
  if (!std::isfinite(physical)) {
    return {CodecError::kNotFinite, s.name, physical};
  }
  if (physical < s.minimum || physical > s.maximum) {
    return {CodecError::kOutOfRange, s.name, physical};
  }
  const auto raw = static_cast<std::int64_t>(std::llround((physical - s.offset) / s.factor));
  const std::uint64_t mask = s.length == 64 ? ~0ULL : ((1ULL << s.length) - 1);
  const std::int64_t lo = s.is_signed ? -(1LL << (s.length - 1)) : 0;
  const std::int64_t hi = s.is_signed ? (1LL << (s.length - 1)) - 1 : static_cast<std::int64_t>(mask);
  if (raw < lo || raw > hi) {
    return {CodecError::kOutOfRange, s.name, physical};
  }
  std::uint64_t bits = frame_bits(frame);
  bits &= ~(mask << s.start_bit);
  bits |= (static_cast<std::uint64_t>(raw) & mask) << s.start_bit;
  store_bits(frame, bits);
  return {};
}

double unpack_signal(const SignalSpec& s, const CanFrame& frame) {
  const std::uint64_t mask = s.length == 64 ? ~0ULL : ((1ULL << s.length) - 1);
  std::uint64_t raw = (frame_bits(frame) >> s.start_bit) & mask;
  std::int64_t value = static_cast<std::int64_t>(raw);
  if (s.is_signed && (raw >> (s.length - 1)) != 0) {
    value = static_cast<std::int64_t>(raw | ~mask);
  }
  return static_cast<double>(value) * s.factor + s.offset;
}

std::uint8_t frame_checksum(const CanFrame& frame) {
  unsigned sum = (frame.id & 0xFFu) + ((frame.id >> 8) & 0xFFu);
  for (std::size_t i = 0; i < 7; ++i) {
    sum += frame.data[i];
  }
  return static_cast<std::uint8_t>(0xFFu ^ (sum & 0xFFu));
}

CodecError AliveCounterCheck::check(std::uint8_t counter) {
  const bool ok = !seen_ || counter == ((last_ + 1) & 0x0F);
  seen_ = true;
  last_ = counter;
  return ok ? CodecError::kOk : CodecError::kBadCounter;
}

}  // namespace vil::can
