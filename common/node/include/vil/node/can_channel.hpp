#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "vil/can/can_bus.hpp"

namespace vil::node {

// A CAN bus as the node runtime sees it. In lockstep mode the frames a peer
// sent during a tick are announced in the tick manifest as "can/<name>" with
// the peer's running send count; received frames are held back until a
// manifest releases them, exactly like gated DDS readers, so a CAN link keeps
// lockstep runs deterministic. In real time every received frame is released.
class CanChannel {
 public:
  CanChannel(std::string name, std::unique_ptr<can::CanBus> bus);

  const std::string& name() const { return name_; }
  std::string manifest_topic() const { return "can/" + name_; }
  core::Status send(const can::CanFrame& frame);
  // Reads whatever arrived (non-blocking).
  void poll();
  void set_gated(bool gated) { gated_ = gated; }
  void release_up_to(std::uint64_t received_count) { release_mark_ = std::max(release_mark_, received_count); }
  // Frames released so far and not yet taken, in arrival order.
  template <class Fn>
  void take(Fn&& fn) {
    while (!held_.empty() && (!gated_ || taken_ < release_mark_)) {
      fn(held_.front());
      held_.pop_front();
      ++taken_;
    }
  }
  std::uint64_t sent() const { return sent_; }
  std::uint64_t received() const { return received_; }
  can::CanBus& bus() { return *bus_; }

 private:
  std::string name_;
  std::unique_ptr<can::CanBus> bus_;
  std::deque<can::CanFrame> held_;
  std::vector<can::CanFrame> scratch_;
  bool gated_ = false;
  std::uint64_t sent_ = 0, received_ = 0, taken_ = 0, release_mark_ = 0;
};

}  // namespace vil::node
