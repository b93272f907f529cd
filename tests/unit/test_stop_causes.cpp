// What stopped the ego, stop by stop, on hand-made runs whose answer follows
// from the classes' definitions.
#include <gtest/gtest.h>

#include <cmath>

#include "stop_causes.hpp"

namespace f = vil::front;

namespace {

constexpr double kLineSM = 300.0;

std::vector<f::SignalInterval> red_then_green() {
  return {{"I1/1", kLineSM, "red", 0.0, 30.0}, {"I1/1", kLineSM, "green", 30.0, 60.0}};
}

// A vehicle's samples on the world's 10 Hz steps (one time for every
// vehicle of a step, as in a world/vehicles sample): standing at s_m, or
// moving from s_from at speed_mps.
std::vector<double> steps(double t_from, double t_to) {
  std::vector<double> t;
  for (long k = std::lround(t_from * 10.0); k < std::lround(t_to * 10.0); ++k)
    t.push_back(0.1 * static_cast<double>(k));
  return t;
}
void standing(std::vector<f::NeighbourSample>& out, int id, double t_from, double t_to, double s_m, int lane) {
  for (double t : steps(t_from, t_to)) out.push_back({t, s_m, 4.6, lane, 0.0, id});
}
void moving(std::vector<f::NeighbourSample>& out, int id, double t_from, double t_to, double s_from, double speed_mps,
            int lane) {
  for (double t : steps(t_from, t_to)) out.push_back({t, s_from + speed_mps * (t - t_from), 4.6, lane, speed_mps, id});
}

f::StopFinding classify(const f::FullStop& stop, const std::vector<f::NeighbourSample>& neighbours) {
  const auto findings = f::classify_stops({stop}, {red_then_green(), neighbours});
  EXPECT_EQ(findings.size(), 1U);
  return findings.empty() ? f::StopFinding{} : findings.front();
}

}  // namespace

TEST(StopCauses, FirstAtARedLine) {
  const auto out = classify({10.0, 30.0, 295.0, 0}, {});
  EXPECT_EQ(out.cause, f::StopCause::kRedFirstAtLine);
  EXPECT_EQ(out.signal, "I1/1");
  EXPECT_EQ(out.phase, "red");
  EXPECT_DOUBLE_EQ(out.green_in_s, 20.0);
}

TEST(StopCauses, InAQueueAtRedWithTheOtherLaneStandingToo) {
  std::vector<f::NeighbourSample> n;
  standing(n, 1, 9.0, 32.0, 297.0, 0);  // the queue ahead in the ego's lane
  standing(n, 2, 9.0, 32.0, 290.0, 0);
  moving(n, 3, 5.0, 9.9, 270.0, 5.0, 1);  // the other lane stops short of the line too
  standing(n, 3, 9.9, 31.0, 294.5, 1);
  moving(n, 3, 31.0, 40.0, 294.5, 5.0, 1);
  const auto out = classify({10.0, 32.0, 283.0, 0}, n);
  EXPECT_EQ(out.cause, f::StopCause::kRedInQueue);
  EXPECT_EQ(out.own_lane_ahead, 2);
  EXPECT_EQ(out.other_lane_passed, 0);
}

TEST(StopCauses, TheOtherLanePassingThePlaceAndTheLightMakesItAvoidable) {
  std::vector<f::NeighbourSample> n;
  standing(n, 1, 30.0, 45.0, 290.0, 0);
  moving(n, 2, 33.0, 45.0, 250.0, 8.0, 1);
  const auto out = classify({34.0, 40.0, 283.0, 0}, n);
  EXPECT_EQ(out.cause, f::StopCause::kOtherLanePassed);
  EXPECT_EQ(out.phase, "green");
  EXPECT_EQ(out.other_lane_passed, 1);
  EXPECT_DOUBLE_EQ(out.green_in_s, 0.0);
}

TEST(StopCauses, TrafficInTheOwnLaneOrLongBeforeTheStopDoesNotCount) {
  std::vector<f::NeighbourSample> n;
  standing(n, 1, 30.0, 45.0, 290.0, 0);
  moving(n, 2, 33.0, 45.0, 250.0, 8.0, 0);  // the own lane
  moving(n, 3, 0.0, 12.0, 250.0, 8.0, 1);   // by 28 s before the stop
  EXPECT_EQ(classify({34.0, 40.0, 283.0, 0}, n).cause, f::StopCause::kGreenInQueue);
}

TEST(StopCauses, AnOtherLaneVehicleThatStopsBeforeTheLineDidNotPass) {
  std::vector<f::NeighbourSample> n;
  moving(n, 2, 33.0, 37.0, 260.0, 8.0, 1);  // past the ego's place at 283 m, then a full stop short of the line
  standing(n, 2, 37.0, 45.0, 292.0, 1);
  EXPECT_EQ(classify({34.0, 40.0, 283.0, 0}, n).other_lane_passed, 0);
}

TEST(StopCauses, FarFromAnyLine) {
  const auto out = classify({10.0, 20.0, 50.0, 0}, {});
  EXPECT_EQ(out.cause, f::StopCause::kNotAtLight);
  EXPECT_EQ(out.phase, "none");
  EXPECT_DOUBLE_EQ(out.green_in_s, -1.0);
}

TEST(StopCauses, CountsPerCauseAddUpToTheStops) {
  const auto findings = f::classify_stops({{10.0, 30.0, 295.0, 0}, {10.0, 20.0, 50.0, 0}, {12.0, 30.0, 296.0, 0}},
                                          {red_then_green(), {}});
  const auto n = f::count_by_cause(findings);
  EXPECT_EQ(n[static_cast<std::size_t>(f::StopCause::kRedFirstAtLine)], 2);
  EXPECT_EQ(n[static_cast<std::size_t>(f::StopCause::kNotAtLight)], 1);
  EXPECT_EQ(n[0] + n[1] + n[2] + n[3] + n[4], 3);
}
