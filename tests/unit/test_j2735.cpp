// J2735 codec: round trips over generated messages (every optional field,
// the boundary values of every timing field), constraint errors, and the
// interoperability vectors of ../shared/vectors when that folder exists.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "vil/j2735/hex.hpp"
#include "vil/j2735/ieee1609.hpp"
#include "vil/j2735/j2735.hpp"
#include "vil/j2735/json.hpp"
#include "vil/j2735/time_mark.hpp"

namespace j = vil::j2735;

namespace {

j::Spat decode_spat_frame(const std::vector<std::uint8_t>& bytes) {
  auto frame = j::decode_message_frame(bytes.data(), bytes.size());
  EXPECT_TRUE(frame) << frame.error().message;
  EXPECT_EQ(frame.value().message_id, j::kSpatMessageId);
  auto spat = j::decode_spat(frame.value().value);
  EXPECT_TRUE(spat) << spat.error().message;
  return spat ? spat.value() : j::Spat{};
}

j::Spat round_trip(const j::Spat& spat) {
  auto bytes = j::encode_spat_frame(spat);
  EXPECT_TRUE(bytes) << bytes.error().message;
  return bytes ? decode_spat_frame(bytes.value()) : j::Spat{};
}

j::TimeChangeDetails all_timing(std::uint16_t mark, std::uint8_t confidence) {
  return {mark, mark, mark, mark, confidence, mark};
}

// A SPaT with every optional field present, each timing field at `mark`.
j::Spat full_spat(std::uint16_t mark, std::uint32_t moy, std::uint16_t dsecond) {
  j::MovementEvent event;
  event.event_state = j::MovementPhase::kCautionConflictingTraffic;
  event.timing = all_timing(mark, 15);
  event.speeds.push_back({3, 500, 7, 10000, 255, {{255, {0xde, 0xad}}}});
  event.regional = {{1, {0x01}}};
  j::ConnectionManeuverAssist assist{255, 10000, 0, true, false, {{2, {0x00, 0x01}}}};
  j::MovementState movement{std::string(63, 'm'), 255, {event, event}, {assist}, {{3, {}}}};
  j::IntersectionState x;
  x.name = std::string(63, 'x');
  x.id = {65535, 65535};
  x.revision = 127;
  x.status = 0xfffc;  // the 14 named bits set
  x.moy = moy;
  x.time_stamp = dsecond;
  x.enabled_lanes = {0, 255};
  x.states = {movement};
  x.maneuver_assist_list = {assist};
  x.regional = {{4, std::vector<std::uint8_t>(300, 0x5a)}};  // a long open type: two-byte length
  return {moy, std::string("corridor"), {x, x}, {{5, {0x42}}}};
}

}  // namespace

TEST(J2735Spat, EveryOptionalFieldRoundTripsAtEveryTimingBoundary) {
  for (std::uint16_t mark :
       {std::uint16_t{0}, std::uint16_t{1}, std::uint16_t{35999}, j::kTimeMarkLeapSecond, j::kTimeMarkUnknown}) {
    for (auto [moy, ds] : {std::pair<std::uint32_t, std::uint16_t>{0, 0}, {527040, 65535}, {263520, 59999}}) {
      const auto spat = full_spat(mark, moy, ds);
      EXPECT_EQ(round_trip(spat), spat) << "TimeMark " << mark << ", moy " << moy;
    }
  }
}

TEST(J2735Spat, MinimalMessageRoundTripsWithNothingOptional) {
  j::MovementState m;
  m.signal_group = 0;
  m.state_time_speed = {{j::MovementPhase::kUnavailable, std::nullopt, {}, {}}};
  j::IntersectionState x;
  x.states = {m};
  const j::Spat spat{std::nullopt, std::nullopt, {x}, {}};
  const auto back = round_trip(spat);
  EXPECT_EQ(back, spat);
  EXPECT_FALSE(back.intersections[0].moy.has_value());
  EXPECT_FALSE(back.intersections[0].states[0].state_time_speed[0].timing.has_value());
}

TEST(J2735Spat, EveryMovementPhaseRoundTrips) {
  for (int p = 0; p <= 9; ++p) {
    auto spat = full_spat(100, 1, 1);
    spat.intersections[0].states[0].state_time_speed[0].event_state = static_cast<j::MovementPhase>(p);
    EXPECT_EQ(round_trip(spat), spat) << j::to_string(static_cast<j::MovementPhase>(p));
  }
}

TEST(J2735Spat, EncodeRefusesOutOfRangeValuesNamingTheType) {
  auto spat = full_spat(100, 1, 1);
  spat.intersections[0].states[0].state_time_speed[0].timing->min_end_time = 36002;
  auto bytes = j::encode_spat(spat);
  ASSERT_FALSE(bytes);
  EXPECT_NE(bytes.error().message.find("TimeMark"), std::string::npos) << bytes.error().message;

  spat = full_spat(100, 527041, 1);
  bytes = j::encode_spat(spat);
  ASSERT_FALSE(bytes);
  EXPECT_NE(bytes.error().message.find("MinuteOfTheYear"), std::string::npos) << bytes.error().message;

  spat = full_spat(100, 1, 1);
  spat.intersections[0].name = std::string(64, 'n');
  ASSERT_FALSE(j::encode_spat(spat));
  spat = full_spat(100, 1, 1);
  spat.intersections[0].revision = 128;
  ASSERT_FALSE(j::encode_spat(spat));
  spat = full_spat(100, 1, 1);
  spat.intersections.clear();  // SIZE(1..32)
  ASSERT_FALSE(j::encode_spat(spat));
}

TEST(J2735Spat, DecodeRejectsTruncatedAndGarbageInput) {
  auto bytes = j::encode_spat_frame(full_spat(100, 1, 1)).value();
  for (std::size_t n = 0; n + 1 < bytes.size(); n += 7) {
    auto frame = j::decode_message_frame(bytes.data(), n);
    if (frame) {
      EXPECT_FALSE(j::decode_spat(frame.value().value)) << "truncated at " << n;
    }
  }
  const std::vector<std::uint8_t> garbage(64, 0xff);
  EXPECT_FALSE(j::decode_message_frame(garbage.data(), garbage.size()));
}

TEST(J2735Map, LanesNodesAndConnectionsRoundTrip) {
  j::MapLane lane;
  lane.lane_id = 1;
  lane.name = "eastbound 1";
  lane.ingress_approach = 1;
  lane.ingress_path = true;
  lane.shared_with = 0x3ff;
  lane.maneuvers = 0xfff;
  // One node of each offset size: 10, 11, 12, 13, 14 and 16 bits.
  lane.nodes = {{-512, 511}, {-1024, 1023}, {2047, -2048}, {4095, -4096}, {-8192, 8191}, {32767, -32768}};
  lane.connects_to = {{2, 0x800, j::IntersectionReference{7, 1002}, 2, 1, 3}, {5, std::nullopt, {}, {}, {}, {}}};
  j::MapLane egress;
  egress.lane_id = 2;
  egress.egress_path = true;
  egress.nodes = {{0, 0}, {10000, 0}};
  j::MapIntersection x;
  x.name = "I1";
  x.id = {std::nullopt, 1001};
  x.revision = 3;
  x.ref_lat_1e7deg = 900000001;
  x.ref_lon_1e7deg = -1799999999;
  x.ref_elevation_dm = -4096;
  x.lane_width_cm = 320;
  x.lanes = {lane, egress};
  const j::MapData map{527040, 127, {x}};
  auto bytes = j::encode_map_frame(map);
  ASSERT_TRUE(bytes) << bytes.error().message;
  auto frame = j::decode_message_frame(bytes.value().data(), bytes.value().size());
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame.value().message_id, j::kMapDataMessageId);
  auto back = j::decode_map(frame.value().value);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back.value(), map);
}

TEST(J2735Map, EncodeRefusesAnOffsetBeyondSixteenBits) {
  j::MapLane lane;
  lane.nodes = {{0, 0}, {40000, 0}};
  j::MapIntersection x;
  x.lanes = {lane};
  EXPECT_FALSE(j::encode_map({std::nullopt, 0, {x}}));
}

TEST(J2735TimeMark, HourWrapUnknownAndUtcFields) {
  const j::UtcTime near_end{59, 59'950};  // 00:59:59.95 on 1 January
  EXPECT_EQ(near_end.time_mark(), 35999);
  EXPECT_NEAR(j::seconds_until(5, near_end).value(), 0.55, 1e-9);  // 5 tenths into the next hour
  EXPECT_NEAR(j::seconds_until(35990, near_end).value(), -0.95, 1e-9);
  EXPECT_FALSE(j::seconds_until(j::kTimeMarkUnknown, near_end).has_value());
  EXPECT_EQ(j::time_mark_after(near_end, 1.0), 9);
  // 2026-12-15 01:02:03.456 UTC: day of year 348 (0-based), minute 62 of the day.
  const auto t = j::utc_from_unix_ns(1'797'296'523'456'000'000LL);
  EXPECT_EQ(t.minute_of_year, 348U * 1440U + 62U);
  EXPECT_EQ(t.dsecond_ms, 3456);
  EXPECT_EQ(t.time_mark(), 2 * 600 + 34);
}

TEST(J2735Hex, ParsesEitherCaseAndNamesTheBadDigit) {
  EXPECT_EQ(j::parse_hex("00aBfF").value(), (std::vector<std::uint8_t>{0x00, 0xab, 0xff}));
  EXPECT_EQ(j::to_hex({0x00, 0xab}), "00AB");
  auto bad = j::parse_hex("00zz");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("'z' at position 2"), std::string::npos);
  EXPECT_FALSE(j::parse_hex("abc"));
  EXPECT_EQ(j::parse_hex_line("00aB # origin").value(), (std::vector<std::uint8_t>{0x00, 0xab}));
  EXPECT_TRUE(j::parse_hex_line("").value().empty());
}

// ---- interoperability vectors ---------------------------------------------

namespace {

const std::filesystem::path kVectors = VIL_VECTORS_DIR;

// "<hex> # <origin>" lines.
std::vector<std::vector<std::uint8_t>> read_vector_lines(const std::filesystem::path& file) {
  std::vector<std::vector<std::uint8_t>> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    auto bytes = j::parse_hex_line(line);
    EXPECT_TRUE(bytes) << file << ": " << bytes.error().message;
    if (bytes && !bytes.value().empty()) {
      out.push_back(bytes.value());
    }
  }
  return out;
}

std::vector<long> xml_numbers(const std::string& xml, const std::string& tag) {
  std::vector<long> out;
  const std::regex re("<" + tag + ">(-?[0-9]+)</" + tag + ">");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator(); ++it) {
    out.push_back(std::stol((*it)[1]));
  }
  return out;
}

}  // namespace

TEST(J2735Vectors, EverySpatVectorDecodesAndReencodesBitForBit) {
  if (!std::filesystem::exists(kVectors / "spat_uper.txt")) {
    GTEST_SKIP() << "no interoperability vectors at " << kVectors;
  }
  const auto vectors = read_vector_lines(kVectors / "spat_uper.txt");
  ASSERT_GT(vectors.size(), 0U);
  int reencoded = 0, out_of_range = 0;
  for (std::size_t n = 0; n < vectors.size(); ++n) {
    const auto& bytes = vectors[n];
    auto frame = j::decode_message_frame(bytes.data(), bytes.size());
    ASSERT_TRUE(frame) << "vector " << n + 1 << ": " << frame.error().message;
    ASSERT_EQ(frame.value().message_id, j::kSpatMessageId) << "vector " << n + 1;
    auto spat = j::decode_spat(frame.value().value);
    if (!spat) {
      // A machine-generated stress vector may hold a value beyond a
      // field's range (UPER still has bits for it): refused, with the type named.
      EXPECT_NE(spat.error().message.find("constraint failed"), std::string::npos)
          << "vector " << n + 1 << ": " << spat.error().message;
      ++out_of_range;
      continue;
    }
    ASSERT_FALSE(spat.value().intersections.empty());
    auto again = j::encode_spat(spat.value());
    ASSERT_TRUE(again) << "vector " << n + 1 << ": " << again.error().message;
    reencoded += again.value() == frame.value().value ? 1 : 0;
  }
  EXPECT_LE(out_of_range, 1);  // vector 30 (random values): a startTime of 36028
  EXPECT_EQ(reencoded + out_of_range, static_cast<int>(vectors.size()));
}

TEST(J2735Vectors, DecodedFieldsMatchTheSourcesXer) {
  if (!std::filesystem::exists(kVectors / "spat_uper.txt")) {
    GTEST_SKIP() << "no interoperability vectors at " << kVectors;
  }
  const auto vectors = read_vector_lines(kVectors / "spat_uper.txt");
  int compared = 0;
  for (std::size_t n = 0; n < vectors.size(); ++n) {
    const auto xer_file = kVectors / ("spat_" + std::to_string(n + 1) + ".expected.xml");
    if (!std::filesystem::exists(xer_file)) {
      continue;
    }
    std::stringstream xer;
    xer << std::ifstream(xer_file).rdbuf();
    const auto spat = decode_spat_frame(vectors[n]);
    std::vector<long> groups, min_end, revision;
    for (const auto& x : spat.intersections) {
      revision.push_back(x.revision);
      for (const auto& m : x.states) {
        groups.push_back(m.signal_group);
        for (const auto& e : m.state_time_speed) {
          if (e.timing) {
            min_end.push_back(e.timing->min_end_time);
          }
        }
      }
    }
    EXPECT_EQ(groups, xml_numbers(xer.str(), "signalGroup")) << xer_file;
    EXPECT_EQ(min_end, xml_numbers(xer.str(), "minEndTime")) << xer_file;
    EXPECT_EQ(revision, xml_numbers(xer.str(), "revision")) << xer_file;
    ++compared;
  }
  EXPECT_GT(compared, 0);
}

TEST(J2735Vectors, EveryMapVectorDecodes) {
  if (!std::filesystem::exists(kVectors / "map_uper.txt")) {
    GTEST_SKIP() << "no interoperability vectors at " << kVectors;
  }
  const auto vectors = read_vector_lines(kVectors / "map_uper.txt");
  ASSERT_GT(vectors.size(), 0U);
  for (std::size_t n = 0; n < vectors.size(); ++n) {
    auto frame = j::decode_message_frame(vectors[n].data(), vectors[n].size());
    ASSERT_TRUE(frame) << "MAP " << n + 1 << ": " << frame.error().message;
    ASSERT_EQ(frame.value().message_id, j::kMapDataMessageId);
    auto map = j::decode_map(frame.value().value);
    ASSERT_TRUE(map) << "MAP " << n + 1 << ": " << map.error().message;
    ASSERT_FALSE(map.value().intersections.empty()) << "MAP " << n + 1;
    EXPECT_FALSE(map.value().intersections[0].lanes.empty()) << "MAP " << n + 1;
  }
}

TEST(J2735Vectors, WrappedSpatIsFoundInsideIeee1609Dot2) {
  if (!std::filesystem::exists(kVectors / "spat_wrapped.txt")) {
    GTEST_SKIP() << "no interoperability vectors at " << kVectors;
  }
  const auto wrapped = read_vector_lines(kVectors / "spat_wrapped.txt").at(0);
  auto at = j::locate_message_frame(wrapped.data(), wrapped.size());
  ASSERT_TRUE(at) << at.error().message;
  EXPECT_TRUE(at.value().wrapped);
  EXPECT_EQ(at.value().offset, 7U);
  EXPECT_TRUE(at.value().truncated);  // the fixture declares 124 bytes and holds 75
  const auto spat = decode_spat_frame({wrapped.begin() + 7, wrapped.end()});
  ASSERT_FALSE(spat.intersections.empty());
  // The same message as vector 19, ODE's expected decode of this packet.
  const auto vectors = read_vector_lines(kVectors / "spat_uper.txt");
  ASSERT_GE(vectors.size(), 19U);
  EXPECT_EQ(spat, decode_spat_frame(vectors[18]));
}

TEST(J2735Ieee1609, BareFramesPassAndOtherContentIsRefused) {
  const auto bare = j::encode_spat_frame(full_spat(1, 1, 1)).value();
  auto at = j::locate_message_frame(bare.data(), bare.size());
  ASSERT_TRUE(at);
  EXPECT_FALSE(at.value().wrapped);
  EXPECT_EQ(at.value().offset, 0U);
  std::vector<std::uint8_t> unsecured = {0x03, 0x80, 0x81, static_cast<std::uint8_t>(bare.size())};
  unsecured.insert(unsecured.end(), bare.begin(), bare.end());
  at = j::locate_message_frame(unsecured.data(), unsecured.size());
  ASSERT_TRUE(at) << at.error().message;
  EXPECT_EQ(at.value().offset, 4U);
  EXPECT_FALSE(at.value().truncated);
  const std::vector<std::uint8_t> encrypted = {0x03, 0x82, 0x00, 0x00};
  EXPECT_FALSE(j::locate_message_frame(encrypted.data(), encrypted.size()));
  const std::vector<std::uint8_t> junk = {0x47, 0x45, 0x54};
  EXPECT_FALSE(j::locate_message_frame(junk.data(), junk.size()));
}

TEST(J2735Json, OneObjectPerMessageWithTheOperatorsFields) {
  const auto bytes = j::encode_spat_frame(full_spat(1234, 100, 200)).value();
  const std::string json = j::decode_to_json(bytes).dump();
  for (const char* expected :
       {"\"messageId\":19", "\"id\":65535", "\"revision\":127", "\"moy\":100", "\"timeStamp\":200",
        "\"signalGroup\":255", "\"eventState\":\"caution-Conflicting-Traffic\"", "\"minEndTime\":1234",
        "\"maxEndTime\":1234", "\"likelyTime\":1234"}) {
    EXPECT_NE(json.find(expected), std::string::npos) << expected << " in " << json;
  }
  EXPECT_EQ(json.find('\n'), std::string::npos);
  const std::vector<std::uint8_t> junk = {0x47, 0x45, 0x54};
  EXPECT_TRUE(j::decode_to_json(junk).contains("error"));
  const std::string map = j::decode_to_json(j::encode_map_frame({std::nullopt, 1, {}}).value()).dump();
  EXPECT_NE(map.find("\"messageId\":18"), std::string::npos) << map;
}

// UPER gives TimeMark 16 bits, so 36002..65535 arrive as bits and must be
// refused after decoding. asn1c 0.9.28's code drops a type's own check at its
// first decode unless patched (common/j2735/asn/patch_skeletons.cmake), so
// this test decodes first: ctest runs it in a process of its own.
TEST(J2735Spat, DecodeRefusesAnOutOfRangeTimeMarkOnFirstUse) {
  // One intersection, one movement, one event with startTime 36028 (built by
  // encoding startTime 36001 and rewriting its 16 bits).
  const auto bad = j::parse_hex("00000000000000000010438465E00320").value();
  const auto refused = j::decode_spat(bad);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("TimeMark"), std::string::npos) << refused.error().message;
}
