#pragma once

// Finding the J2735 MessageFrame in a packet as it arrives from a roadside
// unit or receiver: bare, or inside an IEEE 1609.2 Ieee1609Dot2Data (COER)
// whose content is unsecuredData or signedData with an embedded
// unsecuredData payload.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vil/core/result.hpp"

namespace vil::j2735 {

struct FrameLocation {
  std::size_t offset = 0;  // first byte of the MessageFrame
  std::size_t size = 0;    // bytes available from there (the frame may be shorter)
  bool wrapped = false;    // found inside a 1609.2 wrapper
  bool truncated = false;  // the wrapper declares more bytes than the packet holds
};

core::Result<FrameLocation> locate_message_frame(const std::uint8_t* data, std::size_t size);

// The other way: `frame` inside an Ieee1609Dot2Data with unsecuredData content.
std::vector<std::uint8_t> wrap_in_unsecured_data(const std::vector<std::uint8_t>& frame);

}  // namespace vil::j2735
