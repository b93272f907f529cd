#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "vil/can/can_bus.hpp"
#include "vil/node/lockstep_link.hpp"

namespace vil::node {

// A CAN bus as the node runtime sees it: a lockstep link whose frames are
// announced in the manifest as "can/<name>".
class CanChannel final : public LockstepLink {
 public:
  CanChannel(std::string name, std::unique_ptr<can::CanBus> bus);

  const std::string& name() const { return name_; }
  std::string manifest_topic() const override { return "can/" + name_; }
  core::Status send(const can::CanFrame& frame);
  void poll() override;
  void set_gated(bool gated) override { gated_ = gated; }
  void release_up_to(std::uint64_t received_count) override { release_mark_ = std::max(release_mark_, received_count); }
  // Frames released so far and not yet taken, in arrival order.
  template <class Fn>
  void take(Fn&& fn) {
    while (!held_.empty() && (!gated_ || taken_ < release_mark_)) {
      fn(held_.front());
      held_.pop_front();
      ++taken_;
    }
  }
  std::uint64_t sent() const override { return sent_; }
  std::uint64_t received() const override { return received_; }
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
