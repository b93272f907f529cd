#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vil/dds/participant.hpp"
#include "vil/lockstep/protocol.hpp"
#include "vil/metrics/latency_histogram.hpp"

namespace vil::node {

// What a process received on one reader: the counts and latencies its
// metrics report, the last sequence number of each writer (what a lockstep
// manifest is checked against) and, in lockstep, the samples held back
// until a tick's manifest lists them, so that a process sees exactly the
// samples published before the tick, whatever order the network delivered
// them in. Installs itself as the reader's hook for its lifetime.
class InboundTopic final : public dds::ReceiveHook {
 public:
  explicit InboundTopic(dds::ReaderBase& reader);
  ~InboundTopic() override;
  InboundTopic(const InboundTopic&) = delete;
  InboundTopic& operator=(const InboundTopic&) = delete;

  bool on_take(const msg::Header& header, const dds::Reception& reception) override;

  const dds::ReaderBase& reader() const { return reader_; }
  std::string_view topic() const { return reader_.spec().name; }
  std::uint64_t samples_received() const { return received_; }
  // Of samples_received, those this process wrote itself: they reach it
  // without the network, so latency() leaves them out.
  std::uint64_t own_samples_received() const { return own_received_; }
  // Highest sequence number received from the writer in process `source` (0: none yet).
  std::uint64_t last_sequence_from(std::string_view source) const;
  // Samples missing between two received from one writer; 0 for a filtered
  // reader, which misses them by design.
  std::uint64_t sequence_gaps() const { return gaps_; }
  // Receive minus source time of the samples other processes wrote from
  // measure_latency_from on.
  const metrics::LatencyHistogram& latency() const { return latency_; }
  // The same samples' latency in two parts at Fast DDS's reception stamp:
  // the transport's part before it, the wait for this process's take after
  // it (real time only, dds::Reception::reception_to_take_ns).
  const metrics::LatencyHistogram& source_to_reception() const { return source_to_reception_; }
  const metrics::LatencyHistogram& reception_to_take() const { return reception_to_take_; }
  // Samples stamped before source_stamp_ns (a process's run start) waited
  // for its start-up, not for the transport: latency() leaves them out.
  void measure_latency_from(std::int64_t source_stamp_ns) { latency_from_ns_ = source_stamp_ns; }
  std::uint64_t samples_before_measurement() const { return before_measurement_; }

  void set_gated(bool gated) { gated_ = gated; }
  bool gated() const { return gated_; }
  // Delivers the held samples up to the sequence numbers the manifest lists
  // for this topic, stamped now_ns (in lockstep, the tick's time).
  void release(const lockstep::Manifest& manifest, std::int64_t now_ns);
  std::size_t held() const { return held_.size(); }

 private:
  struct HeldSample {
    std::string source;
    std::uint64_t sequence_number;
    std::vector<std::uint8_t> bytes;
  };
  void record_latency(std::int64_t latency_ns, const dds::Reception& reception);
  void note_sequence(const msg::Header& header);
  void raise_release_mark(const std::string& source, std::uint64_t sequence_number);
  bool releasable(const HeldSample& sample) const;

  dds::ReaderBase& reader_;
  std::uint64_t received_ = 0;
  std::uint64_t own_received_ = 0;
  std::uint64_t before_measurement_ = 0;
  std::int64_t latency_from_ns_ = 0;
  std::uint64_t gaps_ = 0;
  std::vector<std::pair<std::string, std::uint64_t>> last_sequence_by_source_;
  metrics::LatencyHistogram latency_;
  metrics::LatencyHistogram source_to_reception_;
  metrics::LatencyHistogram reception_to_take_;
  bool gated_ = false;
  std::deque<HeldSample> held_;
  std::vector<std::pair<std::string, std::uint64_t>> release_mark_by_source_;
};

}  // namespace vil::node
