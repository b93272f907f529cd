#include <gtest/gtest.h>

#include "vil/twin/signal_programme.hpp"

using vil::twin::link_timing;
using vil::twin::ProgrammePhase;
using vil::twin::SignalPhase;

namespace {

// Link 0: main through; link 1: protected left; link 2: side street.
const std::vector<ProgrammePhase> kPhases = {
    {27, "Grr"}, {3, "yrr"}, {6, "rGr"}, {3, "ryr"}, {38, "rrG"}, {3, "rry"},
};

}  // namespace

TEST(SignalProgramme, LinkColoursFollowSumoStateLetters) {
  EXPECT_EQ(vil::twin::link_colour('G'), SignalPhase::kGreen);
  EXPECT_EQ(vil::twin::link_colour('g'), SignalPhase::kGreen);
  EXPECT_EQ(vil::twin::link_colour('y'), SignalPhase::kYellow);
  EXPECT_EQ(vil::twin::link_colour('r'), SignalPhase::kRed);
  EXPECT_EQ(vil::twin::link_colour('u'), SignalPhase::kRed);
  EXPECT_FALSE(vil::twin::link_colour('o').has_value());
}

TEST(SignalProgramme, RedSpansEveryPhaseInWhichTheLinkIsRed) {
  // In the protected-left phase with 2 s left, main through is red for 2 + 3 + 38 + 3 s.
  auto t = link_timing(kPhases, 0, 2, 2.0);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.value().phase, SignalPhase::kRed);
  EXPECT_DOUBLE_EQ(t.value().remaining_s, 46.0);
  EXPECT_EQ(t.value().next[0].phase, SignalPhase::kGreen);
  EXPECT_DOUBLE_EQ(t.value().next[0].duration_s, 27.0);
  EXPECT_EQ(t.value().next[1].phase, SignalPhase::kYellow);
  EXPECT_DOUBLE_EQ(t.value().next[1].duration_s, 3.0);
}

TEST(SignalProgramme, GreenThenYellowThenTheWholeRed) {
  auto t = link_timing(kPhases, 0, 0, 10.5);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.value().phase, SignalPhase::kGreen);
  EXPECT_DOUBLE_EQ(t.value().remaining_s, 10.5);
  EXPECT_EQ(t.value().next[0].phase, SignalPhase::kYellow);
  EXPECT_EQ(t.value().next[1].phase, SignalPhase::kRed);
  EXPECT_DOUBLE_EQ(t.value().next[1].duration_s, 50.0);
}

TEST(SignalProgramme, RedWrapsAroundTheCycleEnd) {
  // Side street: green in phase 4 only; from the last phase it is red through phases 0..3.
  auto t = link_timing(kPhases, 2, 5, 1.0);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.value().phase, SignalPhase::kYellow);
  EXPECT_EQ(t.value().next[0].phase, SignalPhase::kRed);
  EXPECT_DOUBLE_EQ(t.value().next[0].duration_s, 39.0);
  EXPECT_EQ(t.value().next[1].phase, SignalPhase::kGreen);
}

TEST(SignalProgramme, BadPhaseIndexOrLinkIsAnErrorNamingIt) {
  auto a = link_timing(kPhases, 0, 9, 1.0);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("phase index 9"), std::string::npos);
  auto b = link_timing(kPhases, 7, 0, 1.0);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("link 7"), std::string::npos);
}

TEST(SignalProgramme, LanesWhoseLinksShowTheSameColoursShareASignalGroup) {
  const std::vector<ProgrammePhase> phases = {{20, "GGr"}, {3, "yyr"}, {10, "rGG"}, {3, "ryy"}};
  // Lanes 0 and 1 through links 0 and 0 (same), lane 2 through link 1 (green longer).
  const auto groups = vil::twin::group_through_links(phases, {{0, 0}, {1, 0}, {2, 1}});
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].signal_group, 1);
  EXPECT_EQ(groups[0].lane_indices, (std::vector<int>{0, 1}));
  EXPECT_EQ(groups[1].signal_group, 2);
  EXPECT_EQ(groups[1].lane_indices, (std::vector<int>{2}));
}

TEST(SignalProgramme, PositionAtCycleTimeWrapsIntoTheCycle) {
  const auto at = vil::twin::position_at_cycle_time(kPhases, 80.0 + 28.0);  // cycle 80 s; 1 s into phase 1
  EXPECT_EQ(at.phase_index, 1);
  EXPECT_DOUBLE_EQ(at.time_left_s, 2.0);
  const auto before = vil::twin::position_at_cycle_time(kPhases, -1.0);  // the last second of the cycle
  EXPECT_EQ(before.phase_index, 5);
  EXPECT_DOUBLE_EQ(before.time_left_s, 1.0);
}

// Every position of the programme, reported by all three links, is found again.
TEST(SignalProgramme, ReportedColoursAndTimesGiveBackTheProgrammePosition) {
  for (double t = 0.05; t < 80.0; t += 0.5) {
    const auto truth = vil::twin::position_at_cycle_time(kPhases, t);
    std::vector<vil::twin::ReportedLink> reported;
    for (int link = 0; link < 3; ++link) {
      const auto timing = link_timing(kPhases, link, truth.phase_index, truth.time_left_s).value();
      reported.push_back({link, timing.phase, timing.remaining_s});
    }
    const auto found = vil::twin::programme_position(kPhases, reported);
    ASSERT_TRUE(found.has_value()) << "t = " << t;
    EXPECT_EQ(found->phase_index, truth.phase_index) << "t = " << t;
    EXPECT_NEAR(found->time_left_s, truth.time_left_s, 1e-9) << "t = " << t;
  }
}

TEST(SignalProgramme, AReportNoPositionExplainsIsRefused) {
  // Main through green with 40 s left: its green lasts only 27 s in this programme.
  EXPECT_FALSE(vil::twin::programme_position(kPhases, {{0, SignalPhase::kGreen, 40.0}}).has_value());
  // Main green and side street green at once never happens.
  EXPECT_FALSE(vil::twin::programme_position(kPhases, {{0, SignalPhase::kGreen, 5.0}, {2, SignalPhase::kGreen, 5.0}}));
  EXPECT_FALSE(vil::twin::programme_position(kPhases, {}).has_value());
}
