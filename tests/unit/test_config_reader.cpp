#include <gtest/gtest.h>

#include "vil/config/config_reader.hpp"

using vil::config::ConfigReader;

namespace {

std::string error_of(ConfigReader& r) {
  auto s = r.finish();
  return s ? std::string() : s.error().message;
}

}  // namespace

TEST(ConfigReader, ValidDocumentReadsEveryType) {
  auto r = ConfigReader::from_string("a: 1.5\nb: 3\nc: true\nd: hello\ne: [x, y]\ns: {k: 2}\n", "t.yaml");
  EXPECT_DOUBLE_EQ(r.number("a", 0, 2), 1.5);
  EXPECT_EQ(r.integer("b", 0, 5), 3);
  EXPECT_TRUE(r.flag("c"));
  EXPECT_EQ(r.text("d"), "hello");
  EXPECT_EQ(r.text_list("e"), (std::vector<std::string>{"x", "y"}));
  auto s = r.section("s");
  EXPECT_EQ(s.integer("k", 0, 5), 2);
  EXPECT_TRUE(r.finish().ok());
}

TEST(ConfigReader, UnknownKeyIsNamedWithItsPath) {
  auto r = ConfigReader::from_string("planner:\n  rate_hz: 1\n  rate_hzz: 2\n", "planner.yaml");
  auto p = r.section("planner");
  (void)p.number("rate_hz", 0.1, 10);
  const auto e = error_of(r);
  EXPECT_NE(e.find("unknown key 'planner.rate_hzz'"), std::string::npos) << e;
  EXPECT_NE(e.find("planner.yaml"), std::string::npos) << e;
}

TEST(ConfigReader, WrongTypeNamesKeyAndValue) {
  auto r = ConfigReader::from_string("rate_hz: fast\n", "x.yaml");
  (void)r.number("rate_hz", 0, 10);
  const auto e = error_of(r);
  EXPECT_NE(e.find("'rate_hz'"), std::string::npos) << e;
  EXPECT_NE(e.find("'fast'"), std::string::npos) << e;
}

TEST(ConfigReader, OutOfRangeNamesKeyValueAndRange) {
  auto r = ConfigReader::from_string("rate_hz: -3\n", "x.yaml");
  (void)r.number("rate_hz", 0.1, 10);
  const auto e = error_of(r);
  EXPECT_NE(e.find("'rate_hz': value -3 is out of range [0.1, 10]"), std::string::npos) << e;
}

TEST(ConfigReader, ARefusedKeyIsNamedWithItsPathAndTheReason) {
  auto r = ConfigReader::from_string("actuator:\n  e2e:\n    window_s: 20\n", "actuator.yaml");
  auto e2e = r.section("actuator").section("e2e");
  (void)e2e.number("window_s", 0.1, 60);
  e2e.refuse("window_s", "2000 checks at 100 Hz: at most 1024");
  const auto e = error_of(r);
  EXPECT_NE(e.find("key 'actuator.e2e.window_s': 2000 checks at 100 Hz: at most 1024"), std::string::npos) << e;
}

TEST(ConfigReader, IntegerRejectsFractionAndRange) {
  auto r = ConfigReader::from_string("n: 2.5\nm: 99\n", "x.yaml");
  (void)r.integer("n", 0, 10);
  (void)r.integer("m", 0, 10);
  const auto e = error_of(r);
  EXPECT_NE(e.find("'n': expected an integer, got '2.5'"), std::string::npos) << e;
  EXPECT_NE(e.find("'m': value 99 is out of range [0, 10]"), std::string::npos) << e;
}

TEST(ConfigReader, MissingKeyIsAnError) {
  auto r = ConfigReader::from_string("a: 1\n", "x.yaml");
  (void)r.number("a", 0, 2);
  (void)r.number("b", 0, 2);
  EXPECT_NE(error_of(r).find("missing key 'b'"), std::string::npos);
}

TEST(ConfigReader, ChoiceListsAllowedValues) {
  auto r = ConfigReader::from_string("mode: sideways\n", "x.yaml");
  (void)r.choice("mode", {"realtime", "lockstep"});
  const auto e = error_of(r);
  EXPECT_NE(e.find("'sideways' is not one of {lockstep, realtime}"), std::string::npos) << e;
}

TEST(ConfigReader, SectionListReportsIndexedPaths) {
  auto r = ConfigReader::from_string("signals:\n  - {id: a, g: 1}\n  - {id: b, g: x, extra: 1}\n", "s.yaml");
  for (auto& s : r.section_list("signals")) {
    (void)s.text("id");
    (void)s.integer("g", 0, 5);
  }
  const auto e = error_of(r);
  EXPECT_NE(e.find("'signals[1].g': expected an integer, got 'x'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'signals[1].extra'"), std::string::npos) << e;
  EXPECT_EQ(e.find("signals[0]"), std::string::npos) << e;
}

TEST(ConfigReader, InvalidYamlAndMissingFileAreErrors) {
  auto r = ConfigReader::from_string("a: [1, 2\n", "bad.yaml");
  EXPECT_NE(error_of(r).find("invalid YAML"), std::string::npos);
  auto f = ConfigReader::from_file("/nonexistent/vil.yaml");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("/nonexistent/vil.yaml"), std::string::npos);
}

// Found by the configuration fuzzer: a complex YAML key made finish() throw.
TEST(ConfigReader, AListOrMappingAsAKeyIsAnErrorNotAnException) {
  auto r = vil::config::ConfigReader::from_string("a: 1\n? [x, y]\n: 2\n", "test");
  (void)r.integer("a", 0, 10);
  auto ok = r.finish();
  ASSERT_FALSE(ok.ok());
  EXPECT_NE(ok.error().message.find("a key that is a list or mapping"), std::string::npos) << ok.error().message;
}

TEST(ConfigReader, IntegerListsCheckEveryItemNamingItsIndex) {
  auto r = ConfigReader::from_string("a: [1, 2, 3]\nb: [1, x, 300]\n", "test");
  EXPECT_EQ(r.integer_list("a", 0, 10), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(r.integer_list("b", 0, 255), (std::vector<std::int64_t>{1}));
  const auto ok = r.finish();
  ASSERT_FALSE(ok.ok());
  EXPECT_NE(ok.error().message.find("key 'b[1]': expected an integer, got 'x'"), std::string::npos)
      << ok.error().message;
  EXPECT_NE(ok.error().message.find("key 'b[2]': value 300 is out of range [0, 255]"), std::string::npos)
      << ok.error().message;
}

TEST(ConfigReader, NumberListsCheckEveryItemNamingItsIndex) {
  auto r = ConfigReader::from_string("a: [0.4, 1]\nb: [0.5, nan, 4.5, x]\n", "test");
  EXPECT_EQ(r.number_list("a", 0.05, 3.0), (std::vector<double>{0.4, 1.0}));
  EXPECT_EQ(r.number_list("b", 0.05, 3.0), (std::vector<double>{0.5}));
  const auto ok = r.finish();
  ASSERT_FALSE(ok.ok());
  EXPECT_NE(ok.error().message.find("key 'b[1]': expected a number, got 'nan'"), std::string::npos)
      << ok.error().message;
  EXPECT_NE(ok.error().message.find("key 'b[2]': value 4.5 is out of range [0.05, 3]"), std::string::npos)
      << ok.error().message;
  EXPECT_NE(ok.error().message.find("key 'b[3]': expected a number, got 'x'"), std::string::npos) << ok.error().message;
}
