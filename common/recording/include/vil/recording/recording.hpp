#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vil/core/result.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace vil::recording {

// One recorded sample: the CDR bytes as they travelled, with both stamps.
struct RecordedSample {
  std::string topic;
  std::string type;
  std::string source;
  std::uint64_t sequence_number = 0;
  std::int64_t source_stamp_ns = 0;
  std::int64_t receive_stamp_ns = 0;
  std::vector<std::uint8_t> data;
};

struct RecordedTopic {
  std::string name;
  std::string type;
  std::uint64_t count = 0;
};

// SQLite storage in the manner of rosbag2's sqlite3 plugin: a topics table
// and a messages table of serialized payloads. Writes are batched in
// transactions; the file is consistent after every commit.
class RecordingWriter {
 public:
  static core::Result<std::unique_ptr<RecordingWriter>> create(const std::string& path);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  core::Result<int> add_topic(const std::string& name, const std::string& type);
  core::Status write(int topic_id, const std::string& source, std::uint64_t sequence_number,
                     std::int64_t source_stamp_ns, std::int64_t receive_stamp_ns,
                     const std::vector<std::uint8_t>& data);
  core::Status set_metadata(const std::string& key, const std::string& value);
  core::Status commit();
  std::uint64_t written() const { return written_; }

 private:
  RecordingWriter() = default;
  core::Status exec(const char* sql);
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  std::uint64_t written_ = 0;
  std::uint64_t uncommitted_ = 0;
};

class RecordingReader {
 public:
  static core::Result<std::unique_ptr<RecordingReader>> open(const std::string& path);
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  core::Result<std::vector<RecordedTopic>> topics();
  // Samples in recording order; topic empty = every topic. fn returns false to stop.
  core::Status for_each(const std::string& topic, const std::function<bool(const RecordedSample&)>& fn);
  core::Result<std::string> metadata(const std::string& key);
  // Per topic: FNV-1a 64 digest of every payload, in (source, sequence) order.
  // Equal digests mean the same samples carried the same bytes.
  core::Result<std::vector<std::pair<std::string, std::string>>> payload_digests();

 private:
  RecordingReader() = default;
  sqlite3* db_ = nullptr;
};

}  // namespace vil::recording
