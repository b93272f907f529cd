#pragma once

#include <cstdint>
#include <string>

namespace vil::node {

// A link besides DDS that takes part in lockstep (a CAN bus). What a peer
// sent on it during a tick is announced in the tick's manifest under
// manifest_topic() with the peer's running send count; what arrives is held
// back until a manifest releases it, as a gated DDS reader does, so the link
// keeps lockstep runs deterministic. In real time everything is released.
class LockstepLink {
 public:
  virtual ~LockstepLink() = default;
  virtual std::string manifest_topic() const = 0;
  virtual std::uint64_t sent() const = 0;
  virtual std::uint64_t received() const = 0;
  // Reads whatever arrived (non-blocking).
  virtual void poll() = 0;
  virtual void set_gated(bool gated) = 0;
  virtual void release_up_to(std::uint64_t received_count) = 0;
};

}  // namespace vil::node
