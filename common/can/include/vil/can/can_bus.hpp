#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vil/can/frame.hpp"
#include "vil/core/result.hpp"

namespace vil::can {

enum class BusState { kUp, kDown, kBusOff };

struct BusCounters {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t dropped_malformed = 0;  // undecodable packets (UDP backend)
  std::uint64_t error_frames = 0;       // SocketCAN error frames
  std::uint64_t send_failures = 0;
};

// One CAN bus, whatever carries it. Chosen by a URI:
//   socketcan:<ifname>                         raw SocketCAN (vcan0, can0, ...)
//   udp:<local ip>:<port>,<peer ip>:<port>     CAN over UDP, cannelloni framing
// Non-blocking: receive() waits at most timeout_ns (poll) and never blocks longer.
class CanBus {
 public:
  virtual ~CanBus() = default;
  virtual core::Status send(const CanFrame& frame) = 0;
  // Appends up to max_frames received frames to out; returns how many.
  virtual std::size_t receive(std::vector<CanFrame>& out, std::size_t max_frames, std::int64_t timeout_ns) = 0;
  // Only these ids are delivered (empty: all). Applied in the kernel on SocketCAN.
  virtual core::Status set_filters(const std::vector<std::uint32_t>& ids) = 0;
  virtual BusState state() = 0;
  virtual const BusCounters& counters() const = 0;
  virtual const std::string& uri() const = 0;
};

core::Result<std::unique_ptr<CanBus>> open_can_bus(const std::string& uri);

}  // namespace vil::can
