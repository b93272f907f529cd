#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vil/can/frame.hpp"

namespace vil::can {

// CAN over UDP in the cannelloni framing (protocol version 2, classic CAN):
// header version (1 byte) = 2, op code (1) = DATA (0), sequence number (1),
// frame count (2, big-endian); then per frame can_id (4, big-endian, with the
// Linux CAN_EFF_FLAG for extended ids), length (1), data (length bytes).
constexpr std::uint8_t kCannelloniVersion = 2;
constexpr std::uint8_t kCannelloniOpData = 0;
constexpr std::size_t kCannelloniHeaderBytes = 5;

void encode_cannelloni(const CanFrame* frames, std::size_t count, std::uint8_t sequence,
                       std::vector<std::uint8_t>& out);

struct CannelloniPacket {
  std::uint8_t sequence = 0;
  std::vector<CanFrame> frames;
};

// Rejects (with the reason) a wrong version or op code, a truncated packet,
// a frame longer than 8 bytes or CAN FD frames.
std::optional<CannelloniPacket> decode_cannelloni(const std::uint8_t* data, std::size_t size, std::string* error);

}  // namespace vil::can
