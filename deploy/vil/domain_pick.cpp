#include "domain_pick.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>

namespace vil::front {

namespace {

constexpr int kRtpsPortBase = 7400;
constexpr int kRtpsDomainGain = 250;
constexpr int kRtpsUnicastOffset = 10;
constexpr int kCanAutoPortBase = 29000;  // as resolve_can_uri's can_bus: auto

bool udp_port_bindable(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return true;  // nothing to tell: do not hold the pick up
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  const bool bound = ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  ::close(fd);
  return bound;
}

}  // namespace

std::vector<int> ports_of_domain(int domain) {
  return {kRtpsPortBase + kRtpsDomainGain * domain + kRtpsUnicastOffset, kCanAutoPortBase + 2 * domain,
          kCanAutoPortBase + 2 * domain + 1};
}

bool domain_in_use_on_host(int domain) {
  const auto ports = ports_of_domain(domain);
  return !std::all_of(ports.begin(), ports.end(), udp_port_bindable);
}

std::optional<int> pick_free_domain(int first, int count, int start, const std::vector<int>& taken,
                                    const std::function<bool(int)>& in_use) {
  for (int i = 0; i < count; ++i) {
    const int domain = first + (start + i) % count;
    if (std::find(taken.begin(), taken.end(), domain) == taken.end() && !in_use(domain)) return domain;
  }
  return std::nullopt;
}

}  // namespace vil::front
