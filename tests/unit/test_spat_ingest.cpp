// The RSU stand-in's SPaT/MAP and the adapter that reads them: timing
// conversion (hour wrap, unknown), lane mapping from MAP, and every rejection
// reason counted.
#include <gtest/gtest.h>

#include <random>

#include "vil/j2735/hex.hpp"
#include "vil/spat/rsu.hpp"
#include "vil/spat/spat_ingest.hpp"

namespace s = vil::spat;
namespace j = vil::j2735;
using vil::twin::SignalPhase;

namespace {

// Link 0 and 1: main through (lanes 0 and 1); link 2: side street. Cycle 80 s.
s::PlannedIntersection light() {
  s::PlannedIntersection x;
  x.tls_id = "J1";
  x.j2735_id = 1001;
  x.offset_s = 7.0;
  x.through_links = {0, 1};
  x.phases = {{30, "GGr"}, {3, "yyr"}, {2, "rrr"}, {40, "rrG"}, {3, "rry"}, {2, "rrr"}};
  return x;
}

// The test's plausibility limits: the shipped spat_ingest.yaml's.
s::IngestConfig config() {
  s::IngestConfig c;
  c.intersections = {{1001, "I1", {1, 2}}};
  c.max_remaining_s = 300.0;
  c.max_clock_offset_s = 2.0;
  c.max_overdue_s = 0.5;
  return c;
}

// 2026-12-15 00:00:00 UTC plus `s` seconds.
std::int64_t unix_ns(double s) {
  return 1'797'292'800'000'000'000LL + static_cast<std::int64_t>(s * 1e9);
}

std::vector<std::uint8_t> spat_packet(const s::PlannedIntersection& x, double t_s) {
  return j::encode_spat_frame(s::rsu_spat({&x}, unix_ns(t_s), 1)).value();
}

}  // namespace

TEST(SpatIngest, RsuPlanComesBackAsPhaseAndRemainingTimeAtEveryTenth) {
  const auto x = light();
  s::SpatIngest ingest(config());
  for (double t = 0.0; t < 160.0; t += 0.7) {
    const auto packet = spat_packet(x, t);
    const auto r = ingest.ingest(packet.data(), packet.size(), j::utc_from_unix_ns(unix_ns(t)));
    ASSERT_EQ(r.kind, s::IngestResult::Kind::kSpat) << r.detail;
    const auto at = s::plan_position(x, static_cast<double>(unix_ns(t) / 1'000'000) * 1e-3);
    ASSERT_EQ(ingest.signals().size(), 3U);
    for (int link = 0; link < 3; ++link) {
      const auto truth = vil::twin::link_timing(x.phases, link, at.phase_index, at.time_left_s).value();
      const auto& got = ingest.signals()[static_cast<std::size_t>(link)];
      EXPECT_EQ(got.intersection_id, "I1");
      EXPECT_EQ(got.signal_group, link + 1);
      EXPECT_TRUE(got.available);
      EXPECT_EQ(got.phase, truth.phase) << "t = " << t << " link " << link;
      EXPECT_NEAR(got.remaining_s, truth.remaining_s, 0.1) << "t = " << t << " link " << link;  // TimeMark: tenths
      ASSERT_EQ(got.next_phases.size(), 2U);
      EXPECT_EQ(got.next_phases[0].phase, truth.next[0].phase);
      EXPECT_NEAR(got.next_phases[0].duration_s, truth.next[0].duration_s, 0.1);
    }
  }
  EXPECT_EQ(ingest.counters().rejected_total(), 0U);
}

TEST(SpatIngest, EndTimesAcrossTheHourWrapStayAhead) {
  const auto x = light();
  s::SpatIngest ingest(config());
  const double t = 3600.0 - 1.3;  // 00:59:58.7: every end time lies in the next hour
  const auto packet = spat_packet(x, t);
  ASSERT_EQ(ingest.ingest(packet.data(), packet.size(), j::utc_from_unix_ns(unix_ns(t))).kind,
            s::IngestResult::Kind::kSpat);
  for (const auto& g : ingest.signals()) {
    EXPECT_GT(g.remaining_s, 0.0);
    EXPECT_LT(g.remaining_s, 80.0);
  }
}

TEST(SpatIngest, UnknownEndTimeOrDarkMakesTheGroupUnavailable) {
  const auto x = light();
  auto spat = s::rsu_spat({&x}, unix_ns(10), 1);
  auto& timing = *spat.intersections[0].states[0].state_time_speed[0].timing;
  timing.likely_time = j::kTimeMarkUnknown;
  timing.min_end_time = j::kTimeMarkUnknown;
  spat.intersections[0].states[1].state_time_speed[0].event_state = j::MovementPhase::kDark;
  const auto packet = j::encode_spat_frame(spat).value();
  s::SpatIngest ingest(config());
  ASSERT_EQ(ingest.ingest(packet.data(), packet.size(), j::utc_from_unix_ns(unix_ns(10))).kind,
            s::IngestResult::Kind::kSpat);
  EXPECT_FALSE(ingest.signals()[0].available);
  EXPECT_FALSE(ingest.signals()[1].available);
  EXPECT_TRUE(ingest.signals()[2].available);
}

TEST(SpatIngest, MapMapsRouteLanesToTheirSignalGroups) {
  auto x = light();
  x.through_links = {0, 1};
  s::SpatIngest ingest(config());
  const auto map = j::encode_map_frame(s::rsu_map({&x}, 1)).value();
  const auto now = j::utc_from_unix_ns(unix_ns(5));
  ASSERT_EQ(ingest.ingest(map.data(), map.size(), now).kind, s::IngestResult::Kind::kMap);
  const auto packet = spat_packet(x, 5);
  ASSERT_EQ(ingest.ingest(packet.data(), packet.size(), now).kind, s::IngestResult::Kind::kSpat);
  EXPECT_EQ(ingest.signals()[0].lane_indices, std::vector<int>{0});
  EXPECT_EQ(ingest.signals()[1].lane_indices, std::vector<int>{1});
  EXPECT_TRUE(ingest.signals()[2].lane_indices.empty());  // the side street is no route lane
}

TEST(SpatIngest, EveryRejectionIsCountedByItsReason) {
  const auto x = light();
  const auto now = j::utc_from_unix_ns(unix_ns(20));
  s::SpatIngest ingest(config());
  const auto expect = [&](const std::vector<std::uint8_t>& p, s::Rejection why) {
    const auto r = ingest.ingest(p.data(), p.size(), now);
    EXPECT_EQ(r.kind, s::IngestResult::Kind::kRejected);
    EXPECT_EQ(r.rejection, why) << s::to_string(r.rejection) << ": " << r.detail;
    EXPECT_FALSE(r.detail.empty());
  };
  expect({0x47, 0x45, 0x54, 0x20}, s::Rejection::kNoMessageFrame);
  auto good = spat_packet(x, 20);
  expect({good.begin(), good.begin() + 12}, s::Rejection::kUndecodable);
  expect(j::encode_message_frame({20, {0x00}}).value(), s::Rejection::kUnsupportedMessage);
  auto other = x;
  other.j2735_id = 4242;
  expect(spat_packet(other, 20), s::Rejection::kUnknownIntersection);
  expect(spat_packet(x, 25), s::Rejection::kBadTimestamp);  // stamped 5 s ahead of the receiver
  auto spat = s::rsu_spat({&x}, unix_ns(20), 1);
  spat.intersections[0].states[2].state_time_speed[0].timing->likely_time = j::time_mark_after(now, 400.0);
  expect(j::encode_spat_frame(spat).value(), s::Rejection::kImplausibleTiming);
  spat = s::rsu_spat({&x}, unix_ns(20), 1);
  auto& t = *spat.intersections[0].states[0].state_time_speed[0].timing;
  t.max_end_time = static_cast<std::uint16_t>(t.min_end_time - 10);
  expect(j::encode_spat_frame(spat).value(), s::Rejection::kImplausibleTiming);

  const auto& c = ingest.counters();
  EXPECT_EQ(c.received, 7U);
  EXPECT_EQ(c.rejected_total(), 7U);
  EXPECT_EQ(c.rejected[static_cast<std::size_t>(s::Rejection::kImplausibleTiming)], 2U);
  EXPECT_NE(ingest.counters_text().find("bad_timestamp=1"), std::string::npos) << ingest.counters_text();
  EXPECT_TRUE(ingest.signals().empty());  // nothing was accepted
}

TEST(SpatIngest, A1609WrappedPacketIsUnwrapped) {
  const auto x = light();
  const auto frame = spat_packet(x, 3);
  std::vector<std::uint8_t> wrapped = {0x03, 0x81, 0x00, 0x40, 0x03, 0x80, static_cast<std::uint8_t>(frame.size())};
  wrapped.insert(wrapped.end(), frame.begin(), frame.end());
  s::SpatIngest ingest(config());
  EXPECT_EQ(ingest.ingest(wrapped.data(), wrapped.size(), j::utc_from_unix_ns(unix_ns(3))).kind,
            s::IngestResult::Kind::kSpat);
  EXPECT_EQ(ingest.counters().wrapped, 1U);
}

// Mutated packets: every one is accepted or counted as rejected, none crashes.
TEST(SpatIngest, MutatedPacketsAreAllAccountedFor) {
  const auto x = light();
  const auto good = spat_packet(x, 30);
  const auto now = j::utc_from_unix_ns(unix_ns(30));
  s::SpatIngest ingest(config());
  std::mt19937 rng(7);
  for (int i = 0; i < 20000; ++i) {
    auto p = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) {
      p[rng() % p.size()] ^= static_cast<std::uint8_t>(1U << (rng() % 8));
    }
    p.resize(rng() % 8 == 0 ? rng() % p.size() : p.size());
    (void)ingest.ingest(p.data(), p.size(), now);
  }
  const auto& c = ingest.counters();
  EXPECT_EQ(c.received, 20000U);
  EXPECT_EQ(c.spat_decoded + c.map_decoded + c.rejected_total(), c.received);
  EXPECT_GT(c.rejected_total(), 0U);
}

TEST(SignalPlanFile, BadPlansAreRefusedNamingTheField) {
  auto reader = vil::config::ConfigReader::from_string(
      "intersections:\n  - {tls: J1, j2735_id: 1, offset_s: 0, through_links: [0, 9],\n"
      "     phases: [{duration_s: 10, state: Gr}, {duration_s: 5, state: rG}]}\n",
      "test");
  const auto plan = s::read_signal_plan(reader);
  ASSERT_TRUE(reader.finish());
  const auto ok = s::check_signal_plan(plan);
  ASSERT_FALSE(ok);
  EXPECT_NE(ok.error().message.find("through_links: 9"), std::string::npos) << ok.error().message;
}
