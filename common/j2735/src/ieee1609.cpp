#include "vil/j2735/ieee1609.hpp"

#include <string>

namespace vil::j2735 {
namespace {

constexpr std::uint8_t kProtocolVersion = 3;
constexpr std::uint8_t kUnsecuredData = 0x80;  // Ieee1609Dot2Content choice tags in COER
constexpr std::uint8_t kSignedData = 0x81;
constexpr std::uint8_t kPayloadDataPresent = 0x40;  // SignedDataPayload preamble: `data` present

// A J2735 MessageFrame in UPER starts with the extension bit 0 and the
// 15-bit messageId; every standard message id is below 256.
bool looks_like_frame(const std::uint8_t* p, std::size_t n) {
  return n >= 3 && p[0] == 0x00;
}

// COER length determinant: short form (< 128) or 0x8N followed by N bytes.
bool read_length(const std::uint8_t* p, std::size_t n, std::size_t& at, std::size_t& length) {
  if (at >= n) {
    return false;
  }
  const std::uint8_t first = p[at++];
  if ((first & 0x80) == 0) {
    length = first;
    return true;
  }
  const std::size_t bytes = first & 0x7f;
  if (bytes == 0 || bytes > 4 || at + bytes > n) {
    return false;
  }
  length = 0;
  for (std::size_t i = 0; i < bytes; ++i) {
    length = (length << 8) | p[at++];
  }
  return true;
}

core::Result<FrameLocation> unsecured_payload(const std::uint8_t* p, std::size_t n, std::size_t at) {
  std::size_t length = 0;
  if (!read_length(p, n, at, length)) {
    return core::make_error("IEEE 1609.2: bad unsecuredData length");
  }
  if (!looks_like_frame(p + at, n - at)) {
    return core::make_error("IEEE 1609.2: unsecuredData does not hold a J2735 MessageFrame");
  }
  const std::size_t available = n - at;
  return FrameLocation{at, available < length ? available : length, true, available < length};
}

}  // namespace

core::Result<FrameLocation> locate_message_frame(const std::uint8_t* p, std::size_t n) {
  if (looks_like_frame(p, n)) {
    return FrameLocation{0, n, false, false};
  }
  if (n < 3 || p[0] != kProtocolVersion) {
    return core::make_error("no J2735 MessageFrame: neither a bare frame (00 <messageId>) nor IEEE 1609.2 data");
  }
  if (p[1] == kUnsecuredData) {
    return unsecured_payload(p, n, 2);
  }
  if (p[1] != kSignedData) {
    return core::make_error("IEEE 1609.2: content type 0x" + std::to_string(p[1]) + " carries no plain payload");
  }
  // signedData: hashId, then tbsData.payload (a SignedDataPayload whose
  // `data` is another Ieee1609Dot2Data, normally unsecuredData).
  if (n < 6 || (p[3] & kPayloadDataPresent) == 0 || p[4] != kProtocolVersion || p[5] != kUnsecuredData) {
    return core::make_error("IEEE 1609.2 signedData: no embedded unsecuredData payload");
  }
  return unsecured_payload(p, n, 6);
}

std::vector<std::uint8_t> wrap_in_unsecured_data(const std::vector<std::uint8_t>& frame) {
  std::vector<std::uint8_t> out;
  out.reserve(frame.size() + 5);
  out.push_back(kProtocolVersion);
  out.push_back(kUnsecuredData);
  if (frame.size() >= 128) {  // COER long form, two length bytes (a MessageFrame is below 64 KiB)
    out.push_back(0x82);
    out.push_back(static_cast<std::uint8_t>(frame.size() >> 8));
  }
  out.push_back(static_cast<std::uint8_t>(frame.size()));
  out.insert(out.end(), frame.begin(), frame.end());
  return out;
}

}  // namespace vil::j2735
