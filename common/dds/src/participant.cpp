#include "vil/dds/participant.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include <algorithm>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fstream>
#include <mutex>

#include "content_filters.hpp"
#include "vil/dds/cdr.hpp"

namespace vil::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

eprosima::fastrtps::Duration_t to_duration(std::int64_t ns) {
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / core::kNanosPerSecond),
                                        static_cast<std::uint32_t>(ns % core::kNanosPerSecond));
}

std::size_t topic_index(const TopicSpec* spec) {
  return static_cast<std::size_t>(spec - &kTopics[0]);
}

// The XML profiles are process-wide in Fast DDS; load each file once.
core::Status load_profiles_once(const std::string& path) {
  static std::mutex mutex;
  static std::vector<std::string> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (std::find(loaded.begin(), loaded.end(), path) != loaded.end()) {
    return core::Ok{};
  }
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    return core::make_error("cannot load the QoS profiles file '" + path + "' (missing or invalid XML)");
  }
  loaded.push_back(path);
  return core::Ok{};
}

}  // namespace

void PublicationLog::record(std::size_t topic_index, std::uint64_t sequence_number) {
  written_[topic_index] = true;
  last_sequence_[topic_index] = sequence_number;
}

void PublicationLog::clear() {
  written_.fill(false);
}

ReaderBase::ReaderBase(const TopicSpec& spec, const MessageTypeInfo& info, fdds::TopicDataType* type,
                       fdds::DataReader* reader, const core::Clock& clock)
    : spec_(spec), info_(info), type_(type), reader_(reader), clock_(clock), sample_(type->createData()) {}

ReaderBase::~ReaderBase() {
  type_->deleteData(sample_);
}

std::size_t ReaderBase::drain() {
  std::size_t taken = 0;
  fdds::SampleInfo sample_info;
  while (reader_->take_next_sample(sample_, &sample_info) == ReturnCode_t::RETCODE_OK) {
    if (!sample_info.valid_data) {
      continue;
    }
    ++taken;
    const Reception reception = reception_of(sample_info);
    if (hook_ == nullptr || hook_->on_take(info_.header_of(sample_), reception)) {
      deliver(SampleMeta{reception.receive_ns});
    }
  }
  return taken;
}

Reception ReaderBase::reception_of(const fdds::SampleInfo& sample_info) const {
  Reception r;
  r.receive_ns = clock_.now_ns();
  // A writer's GUID starts with its participant's prefix, as this reader's does.
  r.from_own_participant = sample_info.sample_identity.writer_guid().guidPrefix == reader_->guid().guidPrefix;
  if (!clock_.is_simulated()) {
    eprosima::fastrtps::rtps::Time_t dds_now;
    eprosima::fastrtps::rtps::Time_t::now(dds_now);
    r.reception_to_take_ns = dds_now.to_ns() - sample_info.reception_timestamp.to_ns();
  }
  return r;
}

void ReaderBase::deliver(const SampleMeta& meta) {
  if (on_sample) {
    on_sample(sample_, meta);
  }
  if (tap) {
    tap(sample_, meta);
  }
}

bool ReaderBase::deliver_serialized(const std::vector<std::uint8_t>& bytes, const SampleMeta& meta) {
  if (!from_cdr(*type_, bytes, sample_)) {
    return false;
  }
  deliver(meta);
  return true;
}

int ReaderBase::matched_writers() const {
  fdds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

std::optional<std::int64_t> ReaderBase::requested_deadline_ns() const {
  const auto period = reader_->get_qos().deadline().period;
  if (period == eprosima::fastrtps::c_TimeInfinite) return std::nullopt;
  return static_cast<std::int64_t>(period.seconds) * core::kNanosPerSecond + period.nanosec;
}

bool ReaderBase::serialize_current(std::vector<std::uint8_t>& out) const {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type_->getSerializedSizeProvider(sample_)());
  if (!type_->serialize(sample_, &payload)) {
    return false;
  }
  out.assign(payload.data, payload.data + payload.length);
  return true;
}

int WriterBase::matched_readers() const {
  fdds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

bool WriterBase::wait_for_acknowledgments(std::int64_t timeout_ns) {
  return writer_->wait_for_acknowledgments(to_duration(timeout_ns)) == ReturnCode_t::RETCODE_OK;
}

bool WriterBase::write_raw(void* sample, std::uint64_t sequence_number) {
  log_.record(topic_index_, sequence_number);
  return writer_->write(sample);
}

namespace {

core::Status add_security(const ParticipantOptions& options, fdds::DomainParticipantQos& qos) {
  const std::string dir = options.security_dir + "/";
  const std::vector<std::string> files = {"ca.crt", options.process + ".crt", options.process + ".key",
                                          "governance.smime", "permissions.smime"};
  for (const auto& f : files) {
    if (!std::ifstream(dir + f)) {
      return core::make_error("DDS Security: no " + dir + f + " (make it with deploy/security/make_pki.sh)");
    }
  }
  auto& p = qos.properties().properties();
  const auto file = [&](const std::string& f) { return "file://" + dir + f; };
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file("ca.crt"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(options.process + ".crt"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(options.process + ".key"));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("ca.crt"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file("governance.smime"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file("permissions.smime"));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  return core::Ok{};
}

// Everything of the participant's QoS that the options decide, from the
// profiles file, without creating anything.
core::Status participant_qos(const ParticipantOptions& options, fdds::DomainParticipantQos& qos) {
  if (auto loaded = load_profiles_once(options.qos_file); !loaded) {
    return loaded;
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->get_participant_qos_from_profile(options.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    return core::make_error(options.qos_file + ": no participant profile named '" + options.participant_profile + "'");
  }
  qos.name(options.process);
  if (options.drop_data_percent > 0) {
    if (options.drop_data_percent > 100) {
      return core::make_error("drop_data_percent: " + std::to_string(options.drop_data_percent) + " is not 0..100");
    }
    auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    lossy->dropDataMessagesPercentage = static_cast<std::uint8_t>(options.drop_data_percent);
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    qos.transport().user_transports.push_back(lossy);
  }
  if (!options.security_dir.empty()) {
    return add_security(options, qos);
  }
  return core::Ok{};
}

}  // namespace

Participant::Participant(ParticipantOptions options, const core::Clock& clock)
    : options_(std::move(options)), clock_(clock) {}

core::Status Participant::check(const ParticipantOptions& options) {
  fdds::DomainParticipantQos qos;
  return participant_qos(options, qos);
}

core::Result<std::unique_ptr<Participant>> Participant::create(const ParticipantOptions& options,
                                                               const core::Clock& clock) {
  fdds::DomainParticipantQos qos;
  if (auto ok = participant_qos(options, qos); !ok) {
    return ok.error();
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  std::unique_ptr<Participant> self(new Participant(options, clock));
  self->participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options.domain_id), qos);
  if (self->participant_ == nullptr) {
    return core::make_error("cannot create the DDS participant on domain " + std::to_string(options.domain_id));
  }
  for (const char* filter_class : {kWorkingProcessFilter, kNoSampleFilter}) {
    if (self->participant_->register_content_filter_factory(filter_class, &content_filter_factory()) !=
        ReturnCode_t::RETCODE_OK) {
      return core::make_error(std::string("cannot register the DDS content filter ") + filter_class);
    }
  }
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  publisher_qos.partition().push_back("");
  publisher_qos.partition().push_back(process_partition(options.process).c_str());
  self->publisher_ = self->participant_->create_publisher(publisher_qos);
  self->subscriber_ = self->participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (self->publisher_ == nullptr || self->subscriber_ == nullptr) {
    return core::make_error("cannot create the DDS publisher or subscriber");
  }
  self->waitset_ = std::make_unique<fdds::WaitSet>();
  self->guard_ = std::make_unique<fdds::GuardCondition>();
  self->waitset_->attach_condition(*self->guard_);
  return self;
}

Participant::~Participant() {
  if (participant_ == nullptr) {
    return;
  }
  constexpr std::int64_t kFlushTimeoutNs = 500'000'000;
  for (const auto& writer : writers_) {
    (void)writer->wait_for_acknowledgments(kFlushTimeoutNs);
  }
  reader_waitsets_.clear();
  waitset_.reset();  // detaches every condition before the entities go
  readers_.clear();
  writers_.clear();
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

core::Result<fdds::Topic*> Participant::topic_for(const TopicSpec& spec, const MessageTypeInfo& info) {
  for (const auto& [name, topic] : topics_) {
    if (name == spec.name) {
      return topic;
    }
  }
  if (participant_->find_type(info.type_name).empty()) {
    auto type = info.make_type_support();
    fdds::TypeSupport support(type.release());
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      return core::make_error("cannot register DDS type " + info.type_name);
    }
  }
  auto* topic = participant_->create_topic(std::string(spec.name), info.type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    return core::make_error("cannot create DDS topic '" + std::string(spec.name) + "'");
  }
  topics_.emplace_back(std::string(spec.name), topic);
  return topic;
}

namespace {

core::Result<std::pair<const TopicSpec*, const MessageTypeInfo*>> resolve(std::string_view topic_name,
                                                                          const std::string& type_name) {
  const TopicSpec* spec = find_topic(topic_name);
  if (spec == nullptr) {
    return core::make_error("unknown topic '" + std::string(topic_name) + "' (not in the topic table)");
  }
  if (!type_name.empty() && spec->type_name != type_name) {
    return core::make_error("topic '" + std::string(topic_name) + "' carries " + std::string(spec->type_name) +
                            ", not " + type_name);
  }
  const MessageTypeInfo* info = find_message_type(std::string(spec->type_name));
  if (info == nullptr) {
    return core::make_error("no generated type " + std::string(spec->type_name));
  }
  return std::make_pair(spec, info);
}

}  // namespace

core::Result<Participant::ResolvedTopic> Participant::resolve_topic(std::string_view topic_name,
                                                                    const std::string& type_name) {
  auto resolved = resolve(topic_name, type_name);
  if (!resolved) {
    return resolved.error();
  }
  const auto [spec, info] = resolved.value();
  auto topic = topic_for(*spec, *info);
  if (!topic) {
    return topic.error();
  }
  return ResolvedTopic{spec, info, topic.value()};
}

core::Result<Participant::WriterEntity> Participant::create_writer_entity(std::string_view topic_name,
                                                                          const std::string& type_name) {
  auto topic = resolve_topic(topic_name, type_name);
  if (!topic) {
    return topic.error();
  }
  const TopicSpec* spec = topic.value().spec;
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(std::string(spec->name), qos) != ReturnCode_t::RETCODE_OK) {
    return core::make_error(options_.qos_file + ": no data_writer profile for topic '" + std::string(spec->name) + "'");
  }
  auto* writer = publisher_->create_datawriter(topic.value().topic, qos);
  if (writer == nullptr) {
    return core::make_error("cannot create the DDS writer for '" + std::string(spec->name) + "'");
  }
  return WriterEntity{spec, topic_index(spec), writer};
}

core::Result<ReaderBase*> Participant::create_reader(std::string_view topic_name, const std::string& type_name,
                                                     const std::string& reader_profile,
                                                     const std::optional<ReaderFilter>& filter,
                                                     const std::vector<std::string>* peers) {
  auto topic = resolve_topic(topic_name, type_name);
  if (!topic) {
    return topic.error();
  }
  const TopicSpec* spec = topic.value().spec;
  fdds::DataReaderQos qos;
  const std::string profile = reader_profile.empty() ? std::string(spec->name) : reader_profile;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    return core::make_error(options_.qos_file + ": no data_reader profile '" + profile + "'");
  }
  if (!options_.reader_deadlines) qos.deadline().period = eprosima::fastrtps::c_TimeInfinite;
  fdds::TopicDescription* described = topic.value().topic;
  if (filter) {
    described = participant_->create_contentfilteredtopic(std::string(spec->name) + "|" + filter->expression,
                                                          topic.value().topic, filter->expression, {},
                                                          filter->class_name.c_str());
    if (described == nullptr) {
      return core::make_error("cannot create the DDS content filter " + filter->class_name + " '" + filter->expression +
                              "' on '" + std::string(spec->name) + "'");
    }
  }
  fdds::Subscriber* subscriber = peers != nullptr ? peer_subscriber(*peers) : subscriber_;
  auto* reader = subscriber != nullptr ? subscriber->create_datareader(described, qos) : nullptr;
  if (reader == nullptr) {
    return core::make_error("cannot create the DDS reader for '" + std::string(spec->name) + "'");
  }
  reader->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  waitset_->attach_condition(reader->get_statuscondition());
  const MessageTypeInfo* info = topic.value().info;
  auto* type = participant_->find_type(info->type_name).get();
  readers_.push_back(std::make_unique<ReaderBase>(*spec, *info, type, reader, clock_));
  readers_.back()->filtered_ = filter.has_value();
  readers_.back()->peers_only_ = peers != nullptr;
  return readers_.back().get();
}

fdds::Subscriber* Participant::peer_subscriber(const std::vector<std::string>& peers) {
  fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  for (const auto& peer : peers) {
    if (peer != options_.process) qos.partition().push_back(process_partition(peer).c_str());
  }
  // No peers: a partition no process writes in (an empty list would be the default one).
  if (qos.partition().empty()) qos.partition().push_back(process_partition("").c_str());
  return participant_->create_subscriber(qos);
}

bool Participant::reads_only_from_peers(const TopicSpec& spec) const {
  return std::any_of(readers_.begin(), readers_.end(),
                     [&](const auto& reader) { return reader->spec().name == spec.name && reader->peers_only(); });
}

core::Result<ReaderBase*> Participant::generic_reader(std::string_view topic_name, const std::string& reader_profile,
                                                      const std::optional<ReaderFilter>& filter) {
  return create_reader(topic_name, "", reader_profile, filter);
}

void Participant::wait(std::int64_t timeout_ns) {
  wait_on(*waitset_, timeout_ns);
}

void Participant::wait_on(const fdds::WaitSet& waitset, std::int64_t timeout_ns) {
  fdds::ConditionSeq active;
  waitset.wait(active, to_duration(timeout_ns));
  guard_->set_trigger_value(false);
}

void Participant::wait_for(const ReaderBase& reader, std::int64_t timeout_ns) {
  auto it = std::find_if(reader_waitsets_.begin(), reader_waitsets_.end(),
                         [&](const auto& entry) { return entry.first == &reader; });
  if (it == reader_waitsets_.end()) {
    auto waitset = std::make_unique<fdds::WaitSet>();
    waitset->attach_condition(*guard_);
    waitset->attach_condition(reader.reader_->get_statuscondition());
    reader_waitsets_.emplace_back(&reader, std::move(waitset));
    it = std::prev(reader_waitsets_.end());
  }
  wait_on(*it->second, timeout_ns);
}

void Participant::wake() {
  guard_->set_trigger_value(true);
}

std::size_t Participant::drain_readers() {
  std::size_t taken = 0;
  for (auto& reader : readers_) {
    taken += reader->drain();
  }
  return taken;
}

bool Participant::writers_matched(const std::vector<std::string>& run_processes, std::string* missing) const {
  for (const auto& writer : writers_) {
    int expected = 0;
    for (const auto& process : run_processes) {
      const bool own_reader_left_out = process == options_.process && reads_only_from_peers(writer->spec());
      expected += reads_topic(writer->spec(), process) && !own_reader_left_out ? 1 : 0;
    }
    if (writer->matched_readers() < expected) {
      if (missing != nullptr) {
        *missing = std::string(writer->spec().name) + " has matched " + std::to_string(writer->matched_readers()) +
                   " of " + std::to_string(expected) + " readers";
      }
      return false;
    }
  }
  return true;
}

bool Participant::readers_matched(const std::vector<std::string>& run_processes, std::string* missing) const {
  for (const auto& reader : readers_) {
    const int expected =
        writers_in_run(reader->spec(), run_processes, reader->peers_only() ? options_.process : std::string_view{});
    if (reader->matched_writers() < expected) {
      if (missing != nullptr) {
        *missing = std::string(reader->spec().name) + " reader has matched " +
                   std::to_string(reader->matched_writers()) + " of " + std::to_string(expected) + " writers";
      }
      return false;
    }
  }
  return true;
}

ReaderBase* Participant::find_reader(std::string_view topic_name) const {
  for (const auto& reader : readers_) {
    if (reader->spec().name == topic_name) {
      return reader.get();
    }
  }
  return nullptr;
}

}  // namespace vil::dds
