// vil-spat-ingest: the DSRC adapter (the paper's Cohda MK5 feeding the
// laptop). Reads J2735 SPaT/MAP from UDP (or replays a file of UPER hex
// lines), publishes spat/actual, and reports its counters on the heartbeat.
#include <fstream>

#include "spat.h"
#include "udp_socket.hpp"
#include "vil/core/clock.hpp"
#include "vil/j2735/hex.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_cli.hpp"
#include "vil/spat/spat_ingest.hpp"

namespace {

using vil::node::NodeRuntime;

struct IngestNodeConfig {
  std::string listen;
  double poll_rate_hz{};
  vil::spat::IngestConfig ingest;
  std::string replay_path;
};

void read_ingest_section(vil::config::ConfigReader& r, IngestNodeConfig& c) {
  c.listen = r.text("listen");
  c.poll_rate_hz = r.number("poll_rate_hz", 1.0, 1000.0);
  c.ingest.max_remaining_s = r.number("max_remaining_s", 1.0, 3600.0);
  c.ingest.max_clock_offset_s = r.number("max_clock_offset_s", 0.01, 3600.0);
  c.ingest.max_overdue_s = r.number("max_overdue_s", 0.0, 60.0);
  for (auto& x : r.section_list("intersections")) {
    vil::spat::IngestIntersection i;
    i.j2735_id = static_cast<std::uint16_t>(x.integer("j2735_id", 0, 65535));
    i.id = x.text("id");
    for (auto lane : x.integer_list("lane_ids", 0, 255)) {  // J2735 LaneID
      i.lane_ids.push_back(static_cast<std::uint8_t>(lane));
    }
    c.ingest.intersections.push_back(std::move(i));
  }
}

vil::msg::SignalPhase to_msg(vil::twin::SignalPhase phase) {
  switch (phase) {
    case vil::twin::SignalPhase::kGreen: return vil::msg::PHASE_GREEN;
    case vil::twin::SignalPhase::kYellow: return vil::msg::PHASE_YELLOW;
    case vil::twin::SignalPhase::kRed: return vil::msg::PHASE_RED;
  }
  return vil::msg::PHASE_UNAVAILABLE;
}

class IngestNode {
 public:
  IngestNode(NodeRuntime& runtime, IngestNodeConfig config) : runtime_(runtime), config_(std::move(config)) {}
  ~IngestNode() { spdlog::info("SPaT adapter counters: {}", core_.counters_text()); }

  vil::core::Status wire() {
    auto writer = runtime_.participant().writer<vil::msg::Spat>(vil::dds::topic::kSpatActual);
    if (!writer) {
      return writer.error();
    }
    writer_ = writer.value();
    if (!config_.replay_path.empty()) {
      if (auto ok = load_replay(); !ok) {
        return ok;
      }
    } else {
      auto socket = vil::spat::UdpSocket::bind_to(config_.listen);
      if (!socket) {
        return socket.error();
      }
      socket_.emplace(std::move(socket.value()));
      spdlog::info("listening for J2735 on udp {}", config_.listen);
    }
    packet_.reserve(65536);
    runtime_.add_counter("received_packets", &core_.counters().received);
    runtime_.add_counter("rejected_packets", &rejected_packets_);
    runtime_.add_periodic("ingest", config_.poll_rate_hz, [this](std::int64_t) { poll(); });
    return vil::core::Ok{};
  }

 private:
  vil::core::Status load_replay() {
    std::ifstream in(config_.replay_path);
    if (!in) {
      return vil::core::make_error("--replay: cannot read '" + config_.replay_path + "'");
    }
    std::string line;
    while (std::getline(in, line)) {
      auto bytes = vil::j2735::parse_hex_line(line);
      if (bytes && bytes.value().empty()) {
        continue;
      }
      // A bad line is kept as it is: the adapter counts and drops it like any malformed packet.
      replay_.push_back(bytes ? bytes.value() : std::vector<std::uint8_t>(line.begin(), line.end()));
    }
    spdlog::info("replaying {} message(s) from {}", replay_.size(), config_.replay_path);
    return vil::core::Ok{};
  }

  void poll() {
    if (socket_) {
      while (socket_->receive(packet_)) {
        take(packet_);
      }
    } else if (next_replay_ < replay_.size()) {
      take(replay_[next_replay_++]);
      if (next_replay_ == replay_.size()) {
        runtime_.request_finish();
      }
    }
    rejected_packets_ = core_.counters().rejected_total();
    runtime_.set_health(rejected_packets_ > 0 ? vil::msg::HEALTH_DEGRADED : vil::msg::HEALTH_OK, core_.counters_text());
  }

  void take(const std::vector<std::uint8_t>& packet) {
    const auto now = vil::j2735::utc_from_unix_ns(utc_.now_ns());
    const auto r = core_.ingest(packet.data(), packet.size(), now);
    if (r.kind == vil::spat::IngestResult::Kind::kRejected) {
      log_rejection(packet.size(), r);
      return;
    }
    if (r.kind == vil::spat::IngestResult::Kind::kSpat) {
      publish();
    }
  }

  // At most one line a second: a burst of bad packets must not flood the log
  // (every packet is counted by the core and reported on the heartbeat).
  void log_rejection(std::size_t bytes, const vil::spat::IngestResult& r) {
    const std::int64_t now_ns = steady_.now_ns();
    if (last_rejection_log_ns_ >= 0 && now_ns - last_rejection_log_ns_ < vil::core::kNanosPerSecond) {
      ++rejections_not_logged_;
      return;
    }
    spdlog::warn("dropped a {}-byte packet ({}): {}{}", bytes, vil::spat::to_string(r.rejection), r.detail,
                 rejections_not_logged_ == 0
                     ? std::string()
                     : fmt::format(" (and {} more since the last such line)", rejections_not_logged_));
    rejections_not_logged_ = 0;
    last_rejection_log_ns_ = now_ns;
  }

  void publish() {
    const auto& in = core_.signals();
    auto& out = msg_.signals();
    out.resize(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) {
      out[i].intersection_id(in[i].intersection_id);
      out[i].signal_group(in[i].signal_group);
      out[i].lane_indices(in[i].lane_indices);
      out[i].available(in[i].available);
      out[i].phase(in[i].available ? to_msg(in[i].phase) : vil::msg::PHASE_UNAVAILABLE);
      out[i].remaining_s(in[i].remaining_s);
      out[i].next_phases().resize(in[i].next_phases.size());
      for (std::size_t k = 0; k < in[i].next_phases.size(); ++k) {
        out[i].next_phases()[k].phase(to_msg(in[i].next_phases[k].phase));
        out[i].next_phases()[k].duration_s(in[i].next_phases[k].duration_s);
      }
    }
    writer_->publish(msg_);
  }

  NodeRuntime& runtime_;
  IngestNodeConfig config_;
  vil::spat::SpatIngest core_{config_.ingest};
  const vil::core::UtcClock utc_;
  const vil::core::SteadyClock steady_;
  std::int64_t last_rejection_log_ns_ = -1;
  std::uint64_t rejections_not_logged_ = 0;
  std::uint64_t rejected_packets_ = 0;
  std::optional<vil::spat::UdpSocket> socket_;
  std::vector<std::vector<std::uint8_t>> replay_;
  std::size_t next_replay_ = 0;
  std::vector<std::uint8_t> packet_;
  vil::dds::Writer<vil::msg::Spat>* writer_ = nullptr;
  vil::msg::Spat msg_;
};

}  // namespace

int main(int argc, char** argv) {
  vil::node::install_stop_signal_handlers();
  CLI::App app{"vil-spat-ingest: J2735 SPaT/MAP over UDP to spat/actual"};
  vil::node::ProcessCli cli;
  vil::node::add_process_options(app, cli, "config/spat_ingest.yaml");
  std::string listen, replay;
  app.add_option("--listen", listen, "host:port to receive on (overrides spat_ingest.listen)");
  app.add_option("--replay", replay, "replay a file of UPER hex lines (one MessageFrame per line) instead of UDP");
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil-spat-ingest", cli.log_level);
  if (cli.peers.empty()) {
    cli.peers = {std::string(vil::dds::process::kTwin)};
  }
  IngestNodeConfig config;
  auto options = vil::node::load_process_config(cli, "vil-spat-ingest", "spat_ingest",
                                                [&](vil::config::ConfigReader& r) { read_ingest_section(r, config); });
  if (!options) {
    return vil::node::refuse_to_start(options.error());
  }
  if (options.value().mode != vil::node::TimeMode::kRealtime) {
    return vil::node::refuse_to_start(vil::core::make_error("--mode: vil-spat-ingest runs in realtime mode only"));
  }
  config.listen = listen.empty() ? config.listen : listen;
  config.replay_path = replay;
  return vil::node::run_node<IngestNode>(options.value(), std::move(config));
}
