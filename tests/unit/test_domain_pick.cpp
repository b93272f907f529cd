// How `vil run` and `vil experiment` choose a DDS domain no other run of the
// host holds.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>

#include "domain_pick.hpp"

namespace f = vil::front;

namespace {

const auto kNoneInUse = [](int) { return false; };

// A UDP socket bound to the port, as a run's process holds it; closed on scope exit.
class HeldPort {
 public:
  explicit HeldPort(int port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bound_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~HeldPort() { ::close(fd_); }
  HeldPort(const HeldPort&) = delete;
  HeldPort& operator=(const HeldPort&) = delete;
  bool bound() const { return bound_; }

 private:
  int fd_;
  bool bound_ = false;
};

}  // namespace

TEST(DomainPick, RunKTakesDomainFirstPlusKWhenAllAreFree) {
  EXPECT_EQ(f::pick_free_domain(150, 80, 0, {}, kNoneInUse), 150);
  EXPECT_EQ(f::pick_free_domain(150, 80, 7, {}, kNoneInUse), 157);
}

TEST(DomainPick, ADomainTakenOrInUseIsPassedOverAndTheSearchWraps) {
  const auto in_use = [](int d) { return d == 151; };
  EXPECT_EQ(f::pick_free_domain(150, 3, 0, {150}, in_use), 152);
  EXPECT_EQ(f::pick_free_domain(150, 3, 2, {152}, in_use), 150);
}

TEST(DomainPick, NoFreeDomainIsNoPick) {
  EXPECT_EQ(f::pick_free_domain(150, 2, 0, {150}, [](int d) { return d == 151; }), std::nullopt);
  EXPECT_EQ(f::pick_free_domain(150, 0, 0, {}, kNoneInUse), std::nullopt);
}

TEST(DomainPick, TheDomainsPortsAreFastDdsFirstUnicastPortAndTheAutoCanPair) {
  EXPECT_EQ(f::ports_of_domain(150), (std::vector<int>{44910, 29300, 29301}));
}

// Domain 231 is used by no test.
TEST(DomainPick, ADomainIsInUseWhileAProcessHoldsOneOfItsPorts) {
  constexpr int kDomain = 231;
  ASSERT_FALSE(f::domain_in_use_on_host(kDomain)) << "something on this host holds a port of domain 231";
  for (const int port : f::ports_of_domain(kDomain)) {
    const HeldPort held(port);
    ASSERT_TRUE(held.bound()) << port;
    EXPECT_TRUE(f::domain_in_use_on_host(kDomain)) << port;
  }
  EXPECT_FALSE(f::domain_in_use_on_host(kDomain));
}
