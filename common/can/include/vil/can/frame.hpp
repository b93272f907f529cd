#pragma once

#include <array>
#include <cstdint>

namespace vil::can {

// A classic CAN 2.0 data frame (standard or extended id), with the receive
// timestamp where the backend provides one (kernel timestamp on SocketCAN).
struct CanFrame {
  std::uint32_t id = 0;
  bool extended = false;
  std::uint8_t dlc = 0;
  std::array<std::uint8_t, 8> data{};
  std::int64_t timestamp_ns = 0;
};

}  // namespace vil::can
