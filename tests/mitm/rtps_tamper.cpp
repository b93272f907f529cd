// vil-test-rtps-tamper: the man in the middle of the MITM test. Run in the
// network namespace that bridges two others, it takes every forwarded UDP
// packet from the kernel's queue (iptables NFQUEUE) and gives it back,
// changed once SIGUSR1 arrives: the last byte of each RTPS DATA, DATA_FRAG
// and SEC_BODY submessage is inverted (and the UDP checksum cleared, as
// IPv4 allows). At SIGTERM it prints what it forwarded and changed.
#include <arpa/inet.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <sys/socket.h>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

volatile std::sig_atomic_t g_tamper = 0;
volatile std::sig_atomic_t g_stop = 0;

struct Counts {
  unsigned long packets = 0, rtps_packets = 0, changed_packets = 0, changed_submessages = 0;
};

constexpr std::uint8_t kData = 0x15, kDataFrag = 0x16, kSecBody = 0x30;
constexpr std::size_t kRtpsHeader = 20, kUdpHeader = 8, kSubmessageHeader = 4;

// Inverts the last byte of each data-carrying submessage of the RTPS message
// in [msg, msg + len); returns how many it changed.
unsigned tamper_rtps(std::uint8_t* msg, std::size_t len) {
  unsigned changed = 0;
  std::size_t at = kRtpsHeader;
  while (at + kSubmessageHeader <= len) {
    const std::uint8_t id = msg[at];
    const bool little = (msg[at + 1] & 0x01) != 0;
    const std::size_t declared = little ? msg[at + 2] | (msg[at + 3] << 8) : (msg[at + 2] << 8) | msg[at + 3];
    const std::size_t body = at + kSubmessageHeader;
    // A length of 0 on the last submessage: it runs to the end of the message.
    const std::size_t body_len = declared == 0 ? len - body : declared;
    if (body + body_len > len) break;
    if ((id == kData || id == kDataFrag || id == kSecBody) && body_len > 0) {
      msg[body + body_len - 1] ^= 0xFF;
      ++changed;
    }
    at = body + body_len;
  }
  return changed;
}

int on_packet(nfq_q_handle* queue, nfgenmsg*, nfq_data* nfa, void* data) {
  auto& counts = *static_cast<Counts*>(data);
  const nfqnl_msg_packet_hdr* header = nfq_get_msg_packet_hdr(nfa);
  const std::uint32_t id = header != nullptr ? ntohl(header->packet_id) : 0;
  unsigned char* payload = nullptr;
  const int len = nfq_get_payload(nfa, &payload);
  ++counts.packets;
  if (len < 20 || g_tamper == 0) return nfq_set_verdict(queue, id, NF_ACCEPT, 0, nullptr);
  std::vector<std::uint8_t> packet(payload, payload + len);
  const std::size_t ip_header = (packet[0] & 0x0F) * 4u;
  const bool udp = (packet[0] >> 4) == 4 && packet[9] == IPPROTO_UDP;
  const std::size_t rtps = ip_header + kUdpHeader;
  if (!udp || packet.size() < rtps + kRtpsHeader || std::memcmp(&packet[rtps], "RTPS", 4) != 0) {
    return nfq_set_verdict(queue, id, NF_ACCEPT, 0, nullptr);
  }
  ++counts.rtps_packets;
  const unsigned changed = tamper_rtps(&packet[rtps], packet.size() - rtps);
  if (changed == 0) return nfq_set_verdict(queue, id, NF_ACCEPT, 0, nullptr);
  packet[ip_header + 6] = 0;
  packet[ip_header + 7] = 0;
  ++counts.changed_packets;
  counts.changed_submessages += changed;
  return nfq_set_verdict(queue, id, NF_ACCEPT, static_cast<std::uint32_t>(packet.size()), packet.data());
}

}  // namespace

int main(int argc, char** argv) {
  const int queue_num = argc > 1 ? std::atoi(argv[1]) : 0;
  std::signal(SIGUSR1, [](int) { g_tamper = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::signal(SIGINT, [](int) { g_stop = 1; });
  Counts counts;
  nfq_handle* h = nfq_open();
  if (h == nullptr) {
    std::fprintf(stderr, "vil-test-rtps-tamper: nfq_open failed\n");
    return 2;
  }
  nfq_q_handle* queue = nfq_create_queue(h, static_cast<std::uint16_t>(queue_num), &on_packet, &counts);
  if (queue == nullptr || nfq_set_mode(queue, NFQNL_COPY_PACKET, 0xFFFF) < 0) {
    std::fprintf(stderr, "vil-test-rtps-tamper: cannot bind queue %d\n", queue_num);
    nfq_close(h);
    return 2;
  }
  const int fd = nfq_fd(h);
  timeval slice{0, 100'000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &slice, sizeof(slice));
  std::printf("vil-test-rtps-tamper: queue %d, forwarding\n", queue_num);
  std::fflush(stdout);
  std::vector<char> buffer(1 << 17);
  while (g_stop == 0) {
    const auto received = recv(fd, buffer.data(), buffer.size(), 0);
    if (received >= 0) nfq_handle_packet(h, buffer.data(), static_cast<int>(received));
  }
  nfq_destroy_queue(queue);
  nfq_close(h);
  std::printf("vil-test-rtps-tamper: %lu packets forwarded, %lu RTPS while tampering, %lu changed, %lu submessages\n",
              counts.packets, counts.rtps_packets, counts.changed_packets, counts.changed_submessages);
  return 0;
}
