#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>

#include "vil/recording/recording.hpp"

using vil::recording::RecordingReader;
using vil::recording::RecordingWriter;

namespace {
std::string temp_path(const char* tag) {
  return "/tmp/vil_test_recording_" + std::string(tag) + "_" + std::to_string(getpid()) + ".db";
}
void remove_db(const std::string& p) {
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::remove((p + suffix).c_str());
  }
}
}  // namespace

TEST(Recording, WritesAndReadsBackEverySampleInOrder) {
  const auto path = temp_path("rw");
  remove_db(path);
  {
    auto w = RecordingWriter::create(path);
    ASSERT_TRUE(w.ok()) << w.error().message;
    auto a = w.value()->add_topic("a", "T");
    auto b = w.value()->add_topic("b", "U");
    ASSERT_TRUE(a.ok() && b.ok());
    for (std::uint64_t i = 1; i <= 3000; ++i) {
      ASSERT_TRUE(w.value()
                      ->write(i % 2 ? a.value() : b.value(), "src", i, static_cast<std::int64_t>(i) * 10,
                              static_cast<std::int64_t>(i) * 10 + 1, {1, 2, static_cast<std::uint8_t>(i)})
                      .ok());
    }
  }
  auto r = RecordingReader::open(path);
  ASSERT_TRUE(r.ok());
  auto topics = r.value()->topics();
  ASSERT_TRUE(topics.ok());
  ASSERT_EQ(topics.value().size(), 2u);
  EXPECT_EQ(topics.value()[0].count, 1500u);
  std::uint64_t last = 0;
  std::size_t n = 0;
  ASSERT_TRUE(r.value()
                  ->for_each("a",
                             [&](const vil::recording::RecordedSample& s) {
                               EXPECT_GT(s.sequence_number, last);
                               EXPECT_EQ(s.receive_stamp_ns, s.source_stamp_ns + 1);
                               EXPECT_EQ(s.data.size(), 3u);
                               last = s.sequence_number;
                               ++n;
                               return true;
                             })
                  .ok());
  EXPECT_EQ(n, 1500u);
  remove_db(path);
}

TEST(Recording, RefusesToOverwriteAnExistingFile) {
  const auto path = temp_path("exists");
  remove_db(path);
  { ASSERT_TRUE(RecordingWriter::create(path).ok()); }
  auto again = RecordingWriter::create(path);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message.find("already exists"), std::string::npos);
  remove_db(path);
}

TEST(Recording, DigestChangesWhenOnePayloadByteChanges) {
  std::string digests[2];
  for (int variant = 0; variant < 2; ++variant) {
    const auto path = temp_path(variant == 0 ? "d0" : "d1");
    remove_db(path);
    {
      auto w = RecordingWriter::create(path);
      auto t = w.value()->add_topic("t", "T");
      ASSERT_TRUE(w.value()->write(t.value(), "s", 1, 0, 0, {1, 2, 3}).ok());
      ASSERT_TRUE(w.value()->write(t.value(), "s", 2, 0, 0, {4, 5, static_cast<std::uint8_t>(6 + variant)}).ok());
    }
    auto r = RecordingReader::open(path);
    auto d = r.value()->payload_digests();
    ASSERT_TRUE(d.ok());
    ASSERT_EQ(d.value().size(), 1u);
    digests[variant] = d.value()[0].second;
    remove_db(path);
  }
  EXPECT_NE(digests[0], digests[1]);
}

TEST(Recording, OpeningSomethingElseIsAClearError) {
  auto r = RecordingReader::open("/nonexistent/x.db");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/nonexistent/x.db"), std::string::npos);
}
