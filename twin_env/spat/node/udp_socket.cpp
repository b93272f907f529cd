#include "udp_socket.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace vil::spat {

core::Result<sockaddr_in> parse_udp_address(const std::string& text) {
  const auto colon = text.rfind(':');
  sockaddr_in a{};
  a.sin_family = AF_INET;
  char* end = nullptr;
  const long port = colon == std::string::npos ? -1 : std::strtol(text.c_str() + colon + 1, &end, 10);
  if (colon == std::string::npos || port < 0 || port > 65535 || *end != '\0' ||
      inet_pton(AF_INET, text.substr(0, colon).c_str(), &a.sin_addr) != 1) {
    return core::make_error("UDP address '" + text + "': expected IPv4 host:port, e.g. 127.0.0.1:47960");
  }
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  return a;
}

namespace {
core::Result<int> open_socket() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    return core::make_error(std::string("UDP socket: ") + std::strerror(errno));
  }
  return fd;
}
}  // namespace

core::Result<UdpSocket> UdpSocket::bind_to(const std::string& local) {
  auto addr = parse_udp_address(local);
  if (!addr) {
    return addr.error();
  }
  auto fd = open_socket();
  if (!fd) {
    return fd.error();
  }
  const int one = 1;
  (void)::setsockopt(fd.value(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  if (::bind(fd.value(), reinterpret_cast<const sockaddr*>(&addr.value()), sizeof(sockaddr_in)) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd.value());
    return core::make_error("UDP bind " + local + ": " + why);
  }
  return UdpSocket(fd.value(), {});
}

core::Result<UdpSocket> UdpSocket::sender_to(const std::string& peer) {
  auto addr = parse_udp_address(peer);
  if (!addr) {
    return addr.error();
  }
  auto fd = open_socket();
  if (!fd) {
    return fd.error();
  }
  return UdpSocket(fd.value(), addr.value());
}

UdpSocket::UdpSocket(UdpSocket&& o) noexcept : fd_(o.fd_), peer_(o.peer_) {
  o.fd_ = -1;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

core::Status UdpSocket::send(const std::vector<std::uint8_t>& bytes) {
  const ssize_t n =
      ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof(peer_));
  if (n < 0) {
    return core::make_error(std::string("UDP send: ") + std::strerror(errno));
  }
  return core::Ok{};
}

bool UdpSocket::receive(std::vector<std::uint8_t>& out) {
  out.resize(65536);
  const ssize_t n = ::recv(fd_, out.data(), out.size(), 0);
  if (n < 0) {
    out.clear();
    return false;
  }
  out.resize(static_cast<std::size_t>(n));
  return true;
}

bool UdpSocket::wait_readable(int timeout_ms) const {
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0;
}

}  // namespace vil::spat
