#include "vil/node/inbound_topic.hpp"

#include <algorithm>

namespace vil::node {

InboundTopic::InboundTopic(dds::ReaderBase& reader) : reader_(reader) {
  last_sequence_by_source_.reserve(8);
  reader_.set_hook(this);
}

InboundTopic::~InboundTopic() {
  reader_.set_hook(nullptr);
}

bool InboundTopic::on_take(const msg::Header& header, const dds::Reception& reception) {
  if (reception.from_own_participant) {
    ++own_received_;
  } else if (header.source_stamp_ns() < latency_from_ns_) {
    ++before_measurement_;
  } else {
    record_latency(reception.receive_ns - header.source_stamp_ns(), reception);
  }
  note_sequence(header);
  ++received_;
  if (!gated_) {
    return true;
  }
  HeldSample held{header.source(), header.sequence_number(), {}};
  (void)reader_.serialize_current(held.bytes);
  held_.push_back(std::move(held));
  return false;
}

void InboundTopic::record_latency(std::int64_t latency_ns, const dds::Reception& reception) {
  latency_.record(latency_ns);
  if (!reception.reception_to_take_ns) {
    return;
  }
  reception_to_take_.record(*reception.reception_to_take_ns);
  source_to_reception_.record(latency_ns - *reception.reception_to_take_ns);
}

void InboundTopic::note_sequence(const msg::Header& header) {
  for (auto& [source, last] : last_sequence_by_source_) {
    if (source == header.source()) {
      if (!reader_.filtered() && header.sequence_number() > last + 1) {
        gaps_ += header.sequence_number() - last - 1;
      }
      last = std::max(last, header.sequence_number());
      return;
    }
  }
  // First sample from this writer: the only allocation, at start-up.
  last_sequence_by_source_.emplace_back(header.source(), header.sequence_number());
}

std::uint64_t InboundTopic::last_sequence_from(std::string_view source) const {
  for (const auto& [name, last] : last_sequence_by_source_) {
    if (name == source) {
      return last;
    }
  }
  return 0;
}

void InboundTopic::release(const lockstep::Manifest& manifest, std::int64_t now_ns) {
  for (const auto& ref : manifest) {
    if (ref.topic == topic()) {
      raise_release_mark(ref.source, ref.sequence_number);
    }
  }
  for (auto it = held_.begin(); it != held_.end();) {
    if (!releasable(*it)) {
      ++it;
      continue;
    }
    // Delivery time, not arrival time, is the receive stamp.
    (void)reader_.deliver_serialized(it->bytes, dds::SampleMeta{now_ns});
    it = held_.erase(it);
  }
}

void InboundTopic::raise_release_mark(const std::string& source, std::uint64_t sequence_number) {
  for (auto& [name, mark] : release_mark_by_source_) {
    if (name == source) {
      mark = std::max(mark, sequence_number);
      return;
    }
  }
  release_mark_by_source_.emplace_back(source, sequence_number);
}

bool InboundTopic::releasable(const HeldSample& sample) const {
  for (const auto& [name, mark] : release_mark_by_source_) {
    if (name == sample.source) {
      return sample.sequence_number <= mark;
    }
  }
  return false;
}

}  // namespace vil::node
