#pragma once

#include <cstdint>

#include "vil/can/frame.hpp"

namespace vil::can {

// Table-driven signal packing for the code generated from vehicle.dbc.
// Little-endian (Intel) signals only: the project's DBC uses no other.
struct SignalSpec {
  const char* name;
  int start_bit;
  int length;
  bool is_signed;
  double factor;
  double offset;
  double minimum;
  double maximum;
};

enum class CodecError {
  kOk,
  kWrongId,
  kWrongLength,
  kBadChecksum,
  kBadCounter,
  kOutOfRange,
  kNotFinite,
};

// What went wrong and where: the signal's name and the offending value.
struct CodecResult {
  CodecError error = CodecError::kOk;
  const char* signal = nullptr;
  double value = 0.0;
  bool ok() const { return error == CodecError::kOk; }
};

const char* to_string(CodecError e);

// Writes the physical value into the frame; range-checked against the DBC's [min, max].
CodecResult pack_signal(const SignalSpec& s, double physical, CanFrame& frame);
double unpack_signal(const SignalSpec& s, const CanFrame& frame);

// 0xFF XOR ((sum of bytes 0..6 + low byte of id + high byte of id) mod 256), stored in byte 7.
std::uint8_t frame_checksum(const CanFrame& frame);

// The 4-bit alive counter must advance by exactly one per frame (mod 16).
class AliveCounterCheck {
 public:
  CodecError check(std::uint8_t counter);
  void reset() { seen_ = false; }

 private:
  bool seen_ = false;
  std::uint8_t last_ = 0;
};

}  // namespace vil::can
