#include "vil/can/cannelloni.hpp"

namespace vil::can {

namespace {
constexpr std::uint32_t kEffFlag = 0x80000000U;  // CAN_EFF_FLAG of <linux/can.h>
constexpr std::uint32_t kEffMask = 0x1FFFFFFFU;
constexpr std::uint32_t kSffMask = 0x000007FFU;
constexpr std::uint8_t kCanFdFlag = 0x80;  // cannelloni marks CAN FD frames in the length byte
}  // namespace

void encode_cannelloni(const CanFrame* frames, std::size_t count, std::uint8_t sequence,
                       std::vector<std::uint8_t>& out) {
  out.clear();
  out.push_back(kCannelloniVersion);
  out.push_back(kCannelloniOpData);
  out.push_back(sequence);
  out.push_back(static_cast<std::uint8_t>(count >> 8));
  out.push_back(static_cast<std::uint8_t>(count));
  for (std::size_t i = 0; i < count; ++i) {
    const CanFrame& f = frames[i];
    const std::uint32_t id = f.extended ? ((f.id & kEffMask) | kEffFlag) : (f.id & kSffMask);
    for (int shift = 24; shift >= 0; shift -= 8) {
      out.push_back(static_cast<std::uint8_t>(id >> shift));
    }
    out.push_back(f.dlc);
    out.insert(out.end(), f.data.begin(), f.data.begin() + f.dlc);
  }
}

std::optional<CannelloniPacket> decode_cannelloni(const std::uint8_t* data, std::size_t size, std::string* error) {
  const auto fail = [error](const std::string& why) -> std::optional<CannelloniPacket> {
    *error = why;
    return std::nullopt;
  };
  if (size < kCannelloniHeaderBytes) return fail("packet shorter than the 5-byte header");
  if (data[0] != kCannelloniVersion) return fail("unsupported cannelloni version " + std::to_string(data[0]));
  if (data[1] != kCannelloniOpData) return fail("not a DATA packet (op code " + std::to_string(data[1]) + ")");
  CannelloniPacket packet;
  packet.sequence = data[2];
  const std::size_t count = (static_cast<std::size_t>(data[3]) << 8) | data[4];
  std::size_t at = kCannelloniHeaderBytes;
  for (std::size_t i = 0; i < count; ++i) {
    if (at + 5 > size) return fail("truncated in frame " + std::to_string(i) + " of " + std::to_string(count));
    std::uint32_t id = 0;
    for (int k = 0; k < 4; ++k) id = (id << 8) | data[at + static_cast<std::size_t>(k)];
    const std::uint8_t len = data[at + 4];
    if ((len & kCanFdFlag) != 0) return fail("CAN FD frames are not supported");
    if (len > 8) return fail("frame " + std::to_string(i) + " has length " + std::to_string(len) + " > 8");
    at += 5;
    if (at + len > size) return fail("truncated data in frame " + std::to_string(i));
    CanFrame f;
    f.extended = (id & kEffFlag) != 0;
    f.id = f.extended ? (id & kEffMask) : (id & kSffMask);
    f.dlc = len;
    for (std::size_t b = 0; b < len; ++b) f.data[b] = data[at + b];
    at += len;
    packet.frames.push_back(f);
  }
  if (at != size) return fail("trailing bytes after " + std::to_string(count) + " frames");
  return packet;
}

}  // namespace vil::can
