#include "vil/recording/recording.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <cstdio>
#include <optional>

namespace vil::recording {

namespace {

constexpr std::uint64_t kCommitEvery = 2000;

core::Error sqlite_error(sqlite3* db, const std::string& what) {
  return core::make_error(what + ": " + (db != nullptr ? sqlite3_errmsg(db) : "out of memory"));
}

}  // namespace

core::Result<std::unique_ptr<RecordingWriter>> RecordingWriter::create(const std::string& path) {
  if (access(path.c_str(), F_OK) == 0) {
    return core::make_error("recording '" + path + "' already exists; refusing to overwrite it");
  }
  std::unique_ptr<RecordingWriter> self(new RecordingWriter());
  if (sqlite3_open_v2(path.c_str(), &self->db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    return sqlite_error(self->db_, "cannot create recording '" + path + "'");
  }
  const char* schema =
      "PRAGMA journal_mode=WAL;"
      "PRAGMA synchronous=NORMAL;"
      "CREATE TABLE IF NOT EXISTS topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, type TEXT NOT NULL,"
      " serialization_format TEXT NOT NULL);"
      "CREATE TABLE IF NOT EXISTS messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL REFERENCES topics(id),"
      " source TEXT NOT NULL, sequence_number INTEGER NOT NULL, source_stamp_ns INTEGER NOT NULL,"
      " receive_stamp_ns INTEGER NOT NULL, data BLOB NOT NULL);"
      "CREATE TABLE IF NOT EXISTS metadata(key TEXT PRIMARY KEY, value TEXT NOT NULL);";
  if (auto s = self->exec(schema); !s) {
    return s.error();
  }
  const char* insert =
      "INSERT INTO messages(topic_id, source, sequence_number, source_stamp_ns, receive_stamp_ns, data)"
      " VALUES(?,?,?,?,?,?)";
  if (sqlite3_prepare_v2(self->db_, insert, -1, &self->insert_, nullptr) != SQLITE_OK) {
    return sqlite_error(self->db_, "cannot prepare the insert statement");
  }
  if (auto s = self->exec("BEGIN"); !s) {
    return s.error();
  }
  return self;
}

RecordingWriter::~RecordingWriter() {
  if (db_ != nullptr) {
    (void)exec("COMMIT");
    sqlite3_finalize(insert_);
    sqlite3_close(db_);
  }
}

core::Status RecordingWriter::exec(const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    std::string text = message != nullptr ? message : "unknown error";
    sqlite3_free(message);
    return core::make_error(std::string("sqlite: ") + text);
  }
  return core::Ok{};
}

core::Result<int> RecordingWriter::add_topic(const std::string& name, const std::string& type) {
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db_, "INSERT OR IGNORE INTO topics(name, type, serialization_format) VALUES(?,?,'cdr')", -1, &stmt,
                     nullptr);
  sqlite3_bind_text(stmt, 1, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 2, type.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(stmt);
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) {
    return sqlite_error(db_, "cannot add topic '" + name + "'");
  }
  sqlite3_prepare_v2(db_, "SELECT id FROM topics WHERE name = ?", -1, &stmt, nullptr);
  sqlite3_bind_text(stmt, 1, name.c_str(), -1, SQLITE_TRANSIENT);
  int id = -1;
  if (sqlite3_step(stmt) == SQLITE_ROW) {
    id = sqlite3_column_int(stmt, 0);
  }
  sqlite3_finalize(stmt);
  if (id < 0) {
    return sqlite_error(db_, "cannot find topic '" + name + "'");
  }
  return id;
}

core::Status RecordingWriter::write(int topic_id, const std::string& source, std::uint64_t sequence_number,
                                    std::int64_t source_stamp_ns, std::int64_t receive_stamp_ns,
                                    const std::vector<std::uint8_t>& data) {
  sqlite3_reset(insert_);
  sqlite3_bind_int(insert_, 1, topic_id);
  sqlite3_bind_text(insert_, 2, source.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(insert_, 3, static_cast<sqlite3_int64>(sequence_number));
  sqlite3_bind_int64(insert_, 4, source_stamp_ns);
  sqlite3_bind_int64(insert_, 5, receive_stamp_ns);
  sqlite3_bind_blob(insert_, 6, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
  if (sqlite3_step(insert_) != SQLITE_DONE) {
    return sqlite_error(db_, "cannot write a sample");
  }
  ++written_;
  if (++uncommitted_ >= kCommitEvery) {
    return commit();
  }
  return core::Ok{};
}

core::Status RecordingWriter::set_metadata(const std::string& key, const std::string& value) {
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db_, "INSERT OR REPLACE INTO metadata(key, value) VALUES(?,?)", -1, &stmt, nullptr);
  sqlite3_bind_text(stmt, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 2, value.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(stmt);
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) {
    return sqlite_error(db_, "cannot write metadata '" + key + "'");
  }
  return core::Ok{};
}

core::Status RecordingWriter::commit() {
  uncommitted_ = 0;
  if (auto s = exec("COMMIT"); !s) {
    return s;
  }
  return exec("BEGIN");
}

core::Result<std::unique_ptr<RecordingReader>> RecordingReader::open(const std::string& path) {
  std::unique_ptr<RecordingReader> self(new RecordingReader());
  if (sqlite3_open_v2(path.c_str(), &self->db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    return sqlite_error(self->db_, "cannot open recording '" + path + "'");
  }
  sqlite3_stmt* probe = nullptr;
  if (sqlite3_prepare_v2(self->db_, "SELECT count(*) FROM messages", -1, &probe, nullptr) != SQLITE_OK) {
    sqlite3_finalize(probe);
    return sqlite_error(self->db_, "'" + path + "' is not a vil recording");
  }
  sqlite3_finalize(probe);
  return self;
}

RecordingReader::~RecordingReader() {
  if (db_ != nullptr) {
    sqlite3_close(db_);
  }
}

core::Result<std::vector<RecordedTopic>> RecordingReader::topics() {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "SELECT t.name, t.type, count(m.id) FROM topics t LEFT JOIN messages m ON m.topic_id = t.id"
                         " GROUP BY t.id ORDER BY t.name",
                         -1, &stmt, nullptr) != SQLITE_OK) {
    return sqlite_error(db_, "cannot list topics");
  }
  std::vector<RecordedTopic> out;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    RecordedTopic t;
    t.name = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    t.type = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 1));
    t.count = static_cast<std::uint64_t>(sqlite3_column_int64(stmt, 2));
    out.push_back(std::move(t));
  }
  sqlite3_finalize(stmt);
  return out;
}

core::Status RecordingReader::for_each(const std::string& topic, const std::function<bool(const RecordedSample&)>& fn) {
  sqlite3_stmt* stmt = nullptr;
  const char* sql =
      "SELECT t.name, t.type, m.source, m.sequence_number, m.source_stamp_ns, m.receive_stamp_ns, m.data"
      " FROM messages m JOIN topics t ON t.id = m.topic_id WHERE (?1 = '' OR t.name = ?1) ORDER BY m.id";
  if (sqlite3_prepare_v2(db_, sql, -1, &stmt, nullptr) != SQLITE_OK) {
    return sqlite_error(db_, "cannot read samples");
  }
  sqlite3_bind_text(stmt, 1, topic.c_str(), -1, SQLITE_TRANSIENT);
  RecordedSample s;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    s.topic = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    s.type = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 1));
    s.source = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 2));
    s.sequence_number = static_cast<std::uint64_t>(sqlite3_column_int64(stmt, 3));
    s.source_stamp_ns = sqlite3_column_int64(stmt, 4);
    s.receive_stamp_ns = sqlite3_column_int64(stmt, 5);
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt, 6));
    s.data.assign(blob, blob + sqlite3_column_bytes(stmt, 6));
    if (!fn(s)) {
      break;
    }
  }
  sqlite3_finalize(stmt);
  return core::Ok{};
}

core::Result<std::string> RecordingReader::metadata(const std::string& key) {
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db_, "SELECT value FROM metadata WHERE key = ?", -1, &stmt, nullptr);
  sqlite3_bind_text(stmt, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  std::optional<std::string> value;
  if (sqlite3_step(stmt) == SQLITE_ROW) {
    value = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  }
  sqlite3_finalize(stmt);
  if (!value) {
    return core::make_error("recording has no metadata '" + key + "'");
  }
  return *value;
}

core::Result<std::vector<std::pair<std::string, std::string>>> RecordingReader::payload_digests() {
  sqlite3_stmt* stmt = nullptr;
  const char* sql =
      "SELECT t.name, m.data FROM messages m JOIN topics t ON t.id = m.topic_id"
      " ORDER BY t.name, m.source, m.sequence_number";
  if (sqlite3_prepare_v2(db_, sql, -1, &stmt, nullptr) != SQLITE_OK) {
    return sqlite_error(db_, "cannot read samples");
  }
  std::vector<std::pair<std::string, std::uint64_t>> state;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    const std::string topic = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    if (state.empty() || state.back().first != topic) {
      state.emplace_back(topic, 14695981039346656037ULL);
    }
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt, 1));
    const int size = sqlite3_column_bytes(stmt, 1);
    std::uint64_t h = state.back().second;
    const auto mix = [&h](std::uint8_t b) { h = (h ^ b) * 1099511628211ULL; };
    for (int i = 0; i < 4; ++i) {
      mix(static_cast<std::uint8_t>(static_cast<unsigned>(size) >> (8 * i)));
    }
    for (int i = 0; i < size; ++i) {
      mix(blob[i]);
    }
    state.back().second = h;
  }
  sqlite3_finalize(stmt);
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [topic, h] : state) {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    out.emplace_back(topic, hex);
  }
  return out;
}

}  // namespace vil::recording
