// vil-recorder: records every sample of every topic of a domain into SQLite
// (or of every topic but those given to --exclude). In lockstep mode it is a
// lockstep participant, so a recording is complete and the same seed gives
// the same recording.
#include <algorithm>

#include "vil/dds/topics.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_cli.hpp"
#include "vil/recording/recording.hpp"

int main(int argc, char** argv) {
  CLI::App app{"vil-recorder: record every topic of a domain into an SQLite file"};
  vil::node::ProcessCli cli;
  vil::node::add_process_options(app, cli, "config/recorder.yaml");
  std::string output;
  app.add_option("--output,-o", output, "recording file to create (required to record)");
  std::vector<std::string> excluded;
  app.add_option("--exclude", excluded, "topics not to record (comma-separated or repeated)")->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil-recorder", cli.log_level);
  const auto is_excluded = [&](std::string_view topic) {
    return std::find(excluded.begin(), excluded.end(), topic) != excluded.end();
  };
  for (const auto& topic : excluded) {
    if (vil::dds::find_topic(topic) == nullptr) {
      return vil::node::refuse_to_start(vil::core::Error{"--exclude: '" + topic + "' is not a topic of this runtime"});
    }
  }
  auto options = vil::node::load_process_config(cli, "vil-recorder", "recorder", [](vil::config::ConfigReader&) {});
  if (!options) {
    return vil::node::refuse_to_start(options.error());
  }
  options.value().receive_every_tick = !is_excluded(vil::dds::topic::kClockTick);
  options.value().heartbeats_from_peers_only = false;
  if (options.value().print_parameters_only) {
    return 0;
  }
  if (options.value().check_config_only) {
    return vil::node::check_config_exit(options.value());
  }
  if (output.empty()) {
    return vil::node::refuse_to_start(vil::core::Error{"--output is required: the recording file to create"});
  }
  auto recording = vil::recording::RecordingWriter::create(output);
  if (!recording) {
    return vil::node::refuse_to_start(recording.error());
  }
  auto& rec = *recording.value();
  (void)rec.set_metadata("mode", cli.mode);
  (void)rec.set_metadata("domain", std::to_string(cli.domain_id));
  std::string excluded_list;
  for (const auto& topic : excluded) excluded_list += (excluded_list.empty() ? "" : ",") + topic;
  (void)rec.set_metadata("excluded_topics", excluded_list);

  vil::node::install_stop_signal_handlers();
  auto runtime = vil::node::NodeRuntime::create(options.value());
  if (!runtime) {
    return vil::node::refuse_to_start(runtime.error());
  }
  std::uint64_t failed = 0;
  std::vector<std::uint8_t> bytes;
  for (const auto& spec : vil::dds::kTopics) {
    auto& participant = runtime.value()->participant();
    // Topics the runtime already reads (heartbeat, clock/tick) are tapped, not read twice.
    // An excluded topic is still subscribed to (every process of a run waits
    // for the recorder to match each of its writers), but its writers send
    // the recorder none of its samples.
    std::optional<vil::dds::ReaderFilter> no_sample;
    if (is_excluded(spec.name)) no_sample = vil::dds::ReaderFilter{vil::dds::kNoSampleFilter, "excluded"};
    vil::core::Result<vil::dds::ReaderBase*> reader = participant.find_reader(spec.name);
    if (reader.value() == nullptr) {
      reader = participant.generic_reader(spec.name, "recorder/" + std::string(spec.name), no_sample);
    }
    if (!reader) {
      reader = participant.generic_reader(spec.name, "recorder", no_sample);
    }
    if (!reader) {
      return vil::node::refuse_to_start(reader.error());
    }
    if (is_excluded(spec.name)) continue;
    auto topic_id = rec.add_topic(std::string(spec.name), std::string(spec.type_name));
    if (!topic_id) {
      return vil::node::refuse_to_start(topic_id.error());
    }
    vil::dds::ReaderBase* base = reader.value();
    const int id = topic_id.value();
    base->tap = [&, base, id](const void* sample, const vil::dds::SampleMeta& meta) {
      const auto& header = base->info().header_of(sample);
      if (!base->serialize_current(bytes) ||
          !rec.write(id, header.source(), header.sequence_number(), header.source_stamp_ns(), meta.receive_ns, bytes)) {
        ++failed;
      }
    };
  }
  const int code = runtime.value()->run();
  runtime.value()->participant().drain_readers();
  (void)rec.commit();
  spdlog::info("recorded {} samples into {} ({} failed)", rec.written(), output, failed);
  return code != 0 ? code : (failed > 0 ? 5 : 0);
}
