#include "vil/node/can_channel.hpp"

namespace vil::node {

CanChannel::CanChannel(std::string name, std::unique_ptr<can::CanBus> bus)
    : name_(std::move(name)), bus_(std::move(bus)) {
  scratch_.reserve(64);
}

core::Status CanChannel::send(const can::CanFrame& frame) {
  auto status = bus_->send(frame);
  if (status) {
    ++sent_;
  }
  return status;
}

void CanChannel::poll() {
  scratch_.clear();
  while (bus_->receive(scratch_, 64, 0) > 0) {
    for (const auto& f : scratch_) {
      held_.push_back(f);
      ++received_;
    }
    scratch_.clear();
  }
}

}  // namespace vil::node
