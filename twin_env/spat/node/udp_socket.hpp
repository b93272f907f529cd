#pragma once

// A UDP socket for the DSRC stand-ins: "host:port" addresses, non-blocking
// receive, errors as values.

#include <netinet/in.h>

#include <cstdint>
#include <string>
#include <vector>

#include "vil/core/result.hpp"

namespace vil::spat {

core::Result<sockaddr_in> parse_udp_address(const std::string& text);  // "127.0.0.1:47960"

class UdpSocket {
 public:
  static core::Result<UdpSocket> bind_to(const std::string& local);   // receive side
  static core::Result<UdpSocket> sender_to(const std::string& peer);  // send side
  UdpSocket(UdpSocket&& o) noexcept;
  UdpSocket& operator=(UdpSocket&&) = delete;
  UdpSocket(const UdpSocket&) = delete;
  ~UdpSocket();

  core::Status send(const std::vector<std::uint8_t>& bytes);
  // One datagram into `out` if one is waiting; false when none is.
  bool receive(std::vector<std::uint8_t>& out);
  // Blocks up to timeout_ms for a datagram to arrive.
  bool wait_readable(int timeout_ms) const;

 private:
  explicit UdpSocket(int fd, sockaddr_in peer) : fd_(fd), peer_(peer) {}
  int fd_ = -1;
  sockaddr_in peer_{};
};

}  // namespace vil::spat
