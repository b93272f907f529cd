#include "vil/can/can_bus.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "vil/can/cannelloni.hpp"

namespace vil::can {

namespace {

core::Error sys_error(const std::string& what) {
  return core::make_error(what + ": " + std::strerror(errno));
}

int poll_timeout_ms(std::int64_t timeout_ns) {
  return timeout_ns <= 0 ? 0 : static_cast<int>(std::max<std::int64_t>(1, timeout_ns / 1'000'000));
}

bool accepted(const std::vector<std::uint32_t>& filters, std::uint32_t id) {
  return filters.empty() || std::find(filters.begin(), filters.end(), id) != filters.end();
}

class FdOwner {
 public:
  explicit FdOwner(int fd = -1) : fd_(fd) {}
  ~FdOwner() {
    if (fd_ >= 0) ::close(fd_);
  }
  FdOwner(const FdOwner&) = delete;
  FdOwner& operator=(const FdOwner&) = delete;
  int get() const { return fd_; }
  void reset(int fd) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_;
};

core::Result<sockaddr_in> parse_endpoint(const std::string& text) {
  const auto colon = text.rfind(':');
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  if (colon == std::string::npos || inet_pton(AF_INET, text.substr(0, colon).c_str(), &addr.sin_addr) != 1) {
    return core::make_error("bad endpoint '" + text + "' (expected <ipv4>:<port>)");
  }
  const int port = std::atoi(text.substr(colon + 1).c_str());
  if (port <= 0 || port > 65535) {
    return core::make_error("bad port in '" + text + "'");
  }
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  return addr;
}

// CAN over UDP (cannelloni framing) for hosts whose kernel has no CAN.
class UdpCanBus final : public CanBus {
 public:
  static core::Result<std::unique_ptr<CanBus>> open(const std::string& uri, const std::string& spec) {
    const auto comma = spec.find(',');
    if (comma == std::string::npos) {
      return core::make_error(uri + ": expected udp:<local ip>:<port>,<peer ip>:<port>");
    }
    auto local = parse_endpoint(spec.substr(0, comma));
    auto peer = parse_endpoint(spec.substr(comma + 1));
    if (!local || !peer) {
      return core::make_error(uri + ": " + (!local ? local.error().message : peer.error().message));
    }
    std::unique_ptr<UdpCanBus> bus(new UdpCanBus(uri, peer.value()));
    bus->fd_.reset(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
    if (bus->fd_.get() < 0) return sys_error(uri + ": socket");
    const int on = 1;
    ::setsockopt(bus->fd_.get(), SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
    if (::bind(bus->fd_.get(), reinterpret_cast<const sockaddr*>(&local.value()), sizeof(sockaddr_in)) != 0) {
      return sys_error(uri + ": bind");
    }
    return std::unique_ptr<CanBus>(std::move(bus));
  }

  core::Status send(const CanFrame& frame) override {
    encode_cannelloni(&frame, 1, sequence_++, packet_);
    const auto n =
        ::sendto(fd_.get(), packet_.data(), packet_.size(), 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    if (n != static_cast<ssize_t>(packet_.size())) {
      ++counters_.send_failures;
      return sys_error(uri_ + ": send");
    }
    ++counters_.sent;
    return core::Ok{};
  }

  std::size_t receive(std::vector<CanFrame>& out, std::size_t max_frames, std::int64_t timeout_ns) override {
    std::size_t got = 0;
    pollfd p{fd_.get(), POLLIN, 0};
    if (::poll(&p, 1, poll_timeout_ms(timeout_ns)) <= 0) return 0;
    std::uint8_t buf[2048];
    std::string error;
    while (got < max_frames) {
      const auto n = ::recv(fd_.get(), buf, sizeof buf, 0);
      if (n <= 0) break;
      const auto packet = decode_cannelloni(buf, static_cast<std::size_t>(n), &error);
      if (!packet) {
        ++counters_.dropped_malformed;
        continue;
      }
      for (const auto& f : packet->frames) {
        if (got < max_frames && accepted(filters_, f.id)) {
          out.push_back(f);
          ++got;
          ++counters_.received;
        }
      }
    }
    return got;
  }

  core::Status set_filters(const std::vector<std::uint32_t>& ids) override {
    filters_ = ids;
    return core::Ok{};
  }
  BusState state() override { return BusState::kUp; }
  const BusCounters& counters() const override { return counters_; }
  const std::string& uri() const override { return uri_; }

 private:
  UdpCanBus(std::string uri, sockaddr_in peer) : uri_(std::move(uri)), peer_(peer) { packet_.reserve(64); }
  std::string uri_;
  sockaddr_in peer_;
  FdOwner fd_;
  std::uint8_t sequence_ = 0;
  std::vector<std::uint8_t> packet_;
  std::vector<std::uint32_t> filters_;
  BusCounters counters_;
};

// Raw SocketCAN: kernel filters, error frames, kernel receive timestamps.
class SocketCanBus final : public CanBus {
 public:
  static core::Result<std::unique_ptr<CanBus>> open(const std::string& uri, const std::string& ifname) {
    std::unique_ptr<SocketCanBus> bus(new SocketCanBus(uri, ifname));
    bus->fd_.reset(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
    if (bus->fd_.get() < 0) {
      return sys_error(uri + ": cannot open a raw CAN socket (does this kernel have AF_CAN / can-raw?)");
    }
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, ifname.c_str(), IFNAMSIZ - 1);
    if (::ioctl(bus->fd_.get(), SIOCGIFINDEX, &ifr) != 0) return sys_error(uri + ": no CAN interface '" + ifname + "'");
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    const can_err_mask_t errors = CAN_ERR_MASK;
    ::setsockopt(bus->fd_.get(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors);
    const int on = 1;
    ::setsockopt(bus->fd_.get(), SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
    if (::bind(bus->fd_.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      return sys_error(uri + ": bind");
    }
    return std::unique_ptr<CanBus>(std::move(bus));
  }

  core::Status send(const CanFrame& frame) override {
    can_frame f{};
    f.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
    f.can_dlc = frame.dlc;
    std::memcpy(f.data, frame.data.data(), frame.dlc);
    if (::write(fd_.get(), &f, sizeof f) != static_cast<ssize_t>(sizeof f)) {
      ++counters_.send_failures;
      if (errno == ENETDOWN) state_ = BusState::kDown;
      return sys_error(uri_ + ": send");
    }
    ++counters_.sent;
    return core::Ok{};
  }

  std::size_t receive(std::vector<CanFrame>& out, std::size_t max_frames, std::int64_t timeout_ns) override {
    pollfd p{fd_.get(), POLLIN, 0};
    if (::poll(&p, 1, poll_timeout_ms(timeout_ns)) <= 0) return 0;
    std::size_t got = 0;
    while (got < max_frames) {
      can_frame f{};
      iovec iov{&f, sizeof f};
      char control[CMSG_SPACE(sizeof(timespec))];
      msghdr msg{};
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = control;
      msg.msg_controllen = sizeof control;
      const auto n = ::recvmsg(fd_.get(), &msg, 0);
      if (n < 0) {
        if (errno == ENETDOWN) state_ = BusState::kDown;
        break;
      }
      if ((f.can_id & CAN_ERR_FLAG) != 0) {
        ++counters_.error_frames;
        if ((f.can_id & CAN_ERR_BUSOFF) != 0) state_ = BusState::kBusOff;
        continue;
      }
      CanFrame frame;
      frame.extended = (f.can_id & CAN_EFF_FLAG) != 0;
      frame.id = frame.extended ? (f.can_id & CAN_EFF_MASK) : (f.can_id & CAN_SFF_MASK);
      frame.dlc = f.can_dlc;
      std::memcpy(frame.data.data(), f.data, std::min<std::size_t>(f.can_dlc, 8));
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
          timespec ts{};
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          frame.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
        }
      }
      state_ = BusState::kUp;
      out.push_back(frame);
      ++counters_.received;
      ++got;
    }
    return got;
  }

  core::Status set_filters(const std::vector<std::uint32_t>& ids) override {
    std::vector<can_filter> filters;
    for (const auto id : ids) filters.push_back({id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
    // An empty kernel filter list delivers nothing; "every id" is the one filter with mask 0.
    if (filters.empty()) filters.push_back({0, 0});
    const void* data = filters.data();
    if (::setsockopt(fd_.get(), SOL_CAN_RAW, CAN_RAW_FILTER, data,
                     static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
      return sys_error(uri_ + ": filters");
    }
    return core::Ok{};
  }

  // Interface down (ip link set down) is seen through its flags; recovery is automatic once it is up.
  BusState state() override {
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, ifname_.c_str(), IFNAMSIZ - 1);
    if (::ioctl(fd_.get(), SIOCGIFFLAGS, &ifr) != 0 || (ifr.ifr_flags & IFF_UP) == 0) {
      state_ = BusState::kDown;
    } else if (state_ == BusState::kDown) {
      state_ = BusState::kUp;
    }
    return state_;
  }
  const BusCounters& counters() const override { return counters_; }
  const std::string& uri() const override { return uri_; }

 private:
  SocketCanBus(std::string uri, std::string ifname) : uri_(std::move(uri)), ifname_(std::move(ifname)) {}
  std::string uri_;
  std::string ifname_;
  FdOwner fd_;
  BusState state_ = BusState::kUp;
  BusCounters counters_;
};

}  // namespace

core::Result<std::unique_ptr<CanBus>> open_can_bus(const std::string& uri) {
  if (uri.rfind("socketcan:", 0) == 0 && uri.size() > 10) {
    return SocketCanBus::open(uri, uri.substr(10));
  }
  if (uri.rfind("udp:", 0) == 0) {
    return UdpCanBus::open(uri, uri.substr(4));
  }
  return core::make_error("unknown CAN bus URI '" + uri +
                          "' (expected socketcan:<ifname> or udp:<ip>:<port>,<ip>:<port>)");
}

}  // namespace vil::can
