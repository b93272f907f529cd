#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vil/core/clock.hpp"
#include "vil/core/result.hpp"
#include "vil/dds/message_registry.hpp"
#include "vil/dds/topics.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class Subscriber;
class DataWriter;
class DataReader;
class Topic;
class WaitSet;
class GuardCondition;
struct SampleInfo;
}  // namespace eprosima::fastdds::dds

namespace vil::dds {

constexpr std::size_t kTopicCount = sizeof(kTopics) / sizeof(kTopics[0]);

// The last sample this process wrote on each topic since the log was last
// cleared: what a lockstep acknowledgement reports. Fixed size, no allocation.
class PublicationLog {
 public:
  void record(std::size_t topic_index, std::uint64_t sequence_number);
  void clear();
  template <class Fn>
  void for_each(Fn&& fn) const {
    for (std::size_t i = 0; i < kTopicCount; ++i) {
      if (written_[i]) {
        fn(kTopics[i], last_sequence_[i]);
      }
    }
  }

 private:
  std::array<bool, kTopicCount> written_{};
  std::array<std::uint64_t, kTopicCount> last_sequence_{};
};

struct SampleMeta {
  std::int64_t receive_ns = 0;
};

// What the transport knows of one sample it took.
struct Reception {
  // This process's clock at the take.
  std::int64_t receive_ns = 0;
  // Written by this reader's own participant: it arrived without the network.
  bool from_own_participant = false;
  // Real time only: the wait from Fast DDS's reception stamp (taken when its
  // receive thread added the sample to the reader's history) to the take, on
  // Fast DDS's clock. A simulated clock's stamps do not compare with it.
  std::optional<std::int64_t> reception_to_take_ns;
};

// The node layer's view of every sample a reader takes (node::InboundTopic):
// it counts, measures and, in lockstep, holds samples back.
class ReceiveHook {
 public:
  virtual ~ReceiveHook() = default;
  // Called for each sample taken, in arrival order, before its delivery.
  // true: deliver it now; false: the hook keeps it (serialize_current) and
  // delivers it later (deliver_serialized).
  virtual bool on_take(const msg::Header& header, const Reception& reception) = 0;
};

// One DataReader of any registered message type. Samples are taken into one
// preallocated buffer; on_sample sees each of them in arrival order.
class ReaderBase {
 public:
  ReaderBase(const TopicSpec& spec, const MessageTypeInfo& info, eprosima::fastdds::dds::TopicDataType* type,
             eprosima::fastdds::dds::DataReader* reader, const core::Clock& clock);
  ~ReaderBase();
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  // Takes every available sample; returns how many were taken.
  std::size_t drain();
  const TopicSpec& spec() const { return spec_; }
  const MessageTypeInfo& info() const { return info_; }
  // A filtered reader holds only what its filter passes: no manifest waits for it.
  bool filtered() const { return filtered_; }
  // A peer reader (Participant::peer_reader) never matches its own process's writer.
  bool peers_only() const { return peers_only_; }
  int matched_writers() const;
  // The deadline this reader requests of its writers; nullopt: none.
  std::optional<std::int64_t> requested_deadline_ns() const;
  // Serializes the sample currently in the buffer (valid inside on_sample and on_take).
  bool serialize_current(std::vector<std::uint8_t>& out) const;
  // Delivers a sample serialize_current made, as if just taken; false when it does not deserialize.
  bool deliver_serialized(const std::vector<std::uint8_t>& bytes, const SampleMeta& meta);
  // nullptr: every sample is delivered as it is taken.
  void set_hook(ReceiveHook* hook) { hook_ = hook; }

  std::function<void(const void* sample, const SampleMeta& meta)> on_sample;
  // A second consumer of every delivered sample (the recorder), so that a
  // process never needs two readers on one topic: the lockstep start-up
  // handshake counts matched readers and assumes one per process and topic.
  std::function<void(const void* sample, const SampleMeta& meta)> tap;

 private:
  friend class Participant;
  void deliver(const SampleMeta& meta);
  Reception reception_of(const eprosima::fastdds::dds::SampleInfo& sample_info) const;

  const TopicSpec& spec_;
  const MessageTypeInfo& info_;
  eprosima::fastdds::dds::TopicDataType* type_;
  eprosima::fastdds::dds::DataReader* reader_;
  const core::Clock& clock_;
  void* sample_;
  ReceiveHook* hook_ = nullptr;
  bool filtered_ = false;
  bool peers_only_ = false;
};

// Typed handle on a ReaderBase owned by the Participant.
template <class T>
class Reader {
 public:
  explicit Reader(ReaderBase* base) : base_(base) {}
  void on_message(std::function<void(const T&, const SampleMeta&)> fn) {
    base_->on_sample = [fn = std::move(fn)](const void* s, const SampleMeta& m) { fn(*static_cast<const T*>(s), m); };
  }
  ReaderBase& base() const { return *base_; }

 private:
  ReaderBase* base_;
};

class WriterBase {
 public:
  WriterBase(const TopicSpec& spec, std::size_t topic_index, eprosima::fastdds::dds::DataWriter* writer,
             PublicationLog& log)
      : spec_(spec), topic_index_(topic_index), writer_(writer), log_(log) {}
  // The participant owns its writers as WriterBase; each is a Writer<T>.
  virtual ~WriterBase() = default;
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;
  const TopicSpec& spec() const { return spec_; }
  int matched_readers() const;
  std::uint64_t last_sequence() const { return sequence_; }
  // Blocks until every matched reliable reader acknowledged every sample, or timeout.
  bool wait_for_acknowledgments(std::int64_t timeout_ns);

 protected:
  bool write_raw(void* sample, std::uint64_t sequence_number);
  std::uint64_t next_sequence() { return ++sequence_; }

 private:
  const TopicSpec& spec_;
  std::size_t topic_index_;
  eprosima::fastdds::dds::DataWriter* writer_;
  PublicationLog& log_;
  std::uint64_t sequence_ = 0;
};

template <class T>
class Writer : public WriterBase {
 public:
  Writer(const TopicSpec& spec, std::size_t topic_index, eprosima::fastdds::dds::DataWriter* writer,
         PublicationLog& log, std::string source, const core::Clock& clock)
      : WriterBase(spec, topic_index, writer, log), source_(std::move(source)), clock_(clock) {}

  // Stamps the header (source, next sequence number, Clock time) and writes.
  bool publish(T& sample) {
    auto& h = sample.header();
    if (h.source() != source_) {
      h.source(source_);
    }
    const std::uint64_t seq = next_sequence();
    h.sequence_number(seq);
    h.source_stamp_ns(clock_.now_ns());
    return write_raw(&sample, seq);
  }

 private:
  std::string source_;
  const core::Clock& clock_;
};

// A reader that receives only the samples of its topic that a content filter
// passes. Fast DDS evaluates the filter in the writer where it can (between
// participants over shared memory or UDP unicast), so a sample that fails it
// is never sent to that reader.
struct ReaderFilter {
  std::string class_name;  // kWorkingProcessFilter or kNoSampleFilter: every participant registers both
  std::string expression;
};
// On clock/tick: the ticks on which the process named by the expression works
// (lockstep::works_on_tick).
inline constexpr const char* kWorkingProcessFilter = "VIL_WORKING_PROCESS";
// On any topic: no sample. The reader still matches every writer (a run's
// start-up handshake counts them); the recorder's reader of a topic it does
// not record.
inline constexpr const char* kNoSampleFilter = "VIL_NO_SAMPLE";

struct ParticipantOptions {
  std::string process;
  int domain_id = 0;
  std::string qos_file;
  std::string participant_profile = "participant";
  // Drills only: when above 0, the participant sends over Fast DDS's test
  // UDPv4 transport, which drops this percentage of its outgoing user DATA
  // submessages (the reliable protocol repairs what it can). Replaces the
  // profile's transports.
  int drop_data_percent = 0;
  // DDS Security: when set, the folder deploy/security/make_pki.sh made
  // (ca.crt, <process>.crt/.key, governance.smime, permissions.smime); the
  // participant authenticates as `process` (PKI-DH), is held to the signed
  // permissions (Access-Permissions) and encrypts as the governance says
  // (AES-GCM-GMAC).
  std::string security_dir = {};
  // false: readers request no deadline. The QoS file's deadlines are
  // wall-clock bounds, which a lockstep run's simulated time does not keep;
  // and each sample restarted the reader's deadline timer. Writers still
  // offer theirs, so a reader in real time still matches them.
  bool reader_deadlines = true;
};

// Owns the Fast DDS creation chain (participant, types, publisher,
// subscriber, topics, writers, readers) and deletes it in reverse order.
// Readers are waited on with one WaitSet (data-available status conditions
// plus a guard condition): the node's own thread does all the work, so no
// middleware thread ever runs project code (see STYLE.md on listeners).
class Participant {
 public:
  static core::Result<std::unique_ptr<Participant>> create(const ParticipantOptions& options, const core::Clock& clock);
  // What create() would refuse in the options (the QoS profiles file, the
  // participant profile, the drop percentage, the DDS Security files),
  // without creating a participant.
  static core::Status check(const ParticipantOptions& options);
  // Waits (bounded) until readers acknowledged what was written, so that a
  // process exiting right after its last write loses nothing.
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <class T>
  core::Result<Writer<T>*> writer(std::string_view topic_name) {
    auto base = create_writer_entity(topic_name, std::string(msg_reflect::MessageTraits<T>::type_name));
    if (!base) {
      return base.error();
    }
    auto w = std::make_unique<Writer<T>>(*base.value().spec, base.value().index, base.value().writer, publications_,
                                         options_.process, clock_);
    auto* raw = w.get();
    writers_.push_back(std::move(w));
    return raw;
  }

  template <class T>
  core::Result<Reader<T>> reader(std::string_view topic_name, const std::optional<ReaderFilter>& filter = {}) {
    auto r = create_reader(topic_name, std::string(msg_reflect::MessageTraits<T>::type_name), "", filter);
    if (!r) {
      return r.error();
    }
    return Reader<T>(r.value());
  }

  // A reader of what the processes named in `peers` write, never of what its
  // own process writes. Fast DDS delivers a sample to a reader in the
  // writer's own process inside write(), before it sends the sample to any
  // other process: a process that read its own heartbeat made its peers
  // wait for that. Every writer is in the default partition and in its
  // process's (process_partition); this reader's subscriber lists only the
  // peers' partitions.
  template <class T>
  core::Result<Reader<T>> peer_reader(std::string_view topic_name, const std::vector<std::string>& peers) {
    auto r = create_reader(topic_name, std::string(msg_reflect::MessageTraits<T>::type_name), "", {}, &peers);
    if (!r) {
      return r.error();
    }
    return Reader<T>(r.value());
  }

  // A reader of whatever type the topic table names, with the QoS of
  // `reader_profile` (the recorder uses its own KEEP_ALL profile).
  core::Result<ReaderBase*> generic_reader(std::string_view topic_name, const std::string& reader_profile,
                                           const std::optional<ReaderFilter>& filter = {});

  // Blocks until a reader has data, wake() is called, or timeout_ns passes.
  void wait(std::int64_t timeout_ns);
  // The same, but only `reader`'s data wakes it: the others' samples wait in
  // their DDS histories for the next drain_readers().
  void wait_for(const ReaderBase& reader, std::int64_t timeout_ns);
  void wake();
  // Takes every available sample on every reader; returns how many.
  std::size_t drain_readers();

  // True when every writer has matched all readers that `run_processes`
  // should have (topic table); `missing` names the first that has not.
  bool writers_matched(const std::vector<std::string>& run_processes, std::string* missing) const;
  // True when every reader has matched the writers of all `run_processes`
  // that write its topic (writers_in_run); `missing` names the first that has not.
  bool readers_matched(const std::vector<std::string>& run_processes, std::string* missing) const;
  ReaderBase* find_reader(std::string_view topic_name) const;
  const std::vector<std::unique_ptr<ReaderBase>>& readers() const { return readers_; }

  PublicationLog& publications() { return publications_; }
  const std::string& process() const { return options_.process; }
  const core::Clock& clock() const { return clock_; }

 private:
  Participant(ParticipantOptions options, const core::Clock& clock);
  struct WriterEntity {
    const TopicSpec* spec;
    std::size_t index;
    eprosima::fastdds::dds::DataWriter* writer;
  };
  struct ResolvedTopic {
    const TopicSpec* spec;
    const MessageTypeInfo* info;
    eprosima::fastdds::dds::Topic* topic;
  };
  core::Result<ResolvedTopic> resolve_topic(std::string_view topic_name, const std::string& type_name);
  core::Result<WriterEntity> create_writer_entity(std::string_view topic_name, const std::string& type_name);
  core::Result<ReaderBase*> create_reader(std::string_view topic_name, const std::string& type_name,
                                          const std::string& reader_profile = "",
                                          const std::optional<ReaderFilter>& filter = {},
                                          const std::vector<std::string>* peers = nullptr);
  // A peer reader's subscriber: in the partitions of `peers` other than this process.
  eprosima::fastdds::dds::Subscriber* peer_subscriber(const std::vector<std::string>& peers);
  // Does this participant read `spec` only from its peers (then its own writer has no reader here)?
  bool reads_only_from_peers(const TopicSpec& spec) const;
  core::Result<eprosima::fastdds::dds::Topic*> topic_for(const TopicSpec& spec, const MessageTypeInfo& info);
  // Waits on `waitset`, then clears the guard condition that wake() raised.
  void wait_on(const eprosima::fastdds::dds::WaitSet& waitset, std::int64_t timeout_ns);

  ParticipantOptions options_;
  const core::Clock& clock_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::unique_ptr<eprosima::fastdds::dds::WaitSet> waitset_;
  std::unique_ptr<eprosima::fastdds::dds::GuardCondition> guard_;
  std::vector<std::pair<const ReaderBase*, std::unique_ptr<eprosima::fastdds::dds::WaitSet>>> reader_waitsets_;
  std::vector<std::pair<std::string, eprosima::fastdds::dds::Topic*>> topics_;
  std::vector<std::unique_ptr<WriterBase>> writers_;
  std::vector<std::unique_ptr<ReaderBase>> readers_;
  PublicationLog publications_;
};

}  // namespace vil::dds
