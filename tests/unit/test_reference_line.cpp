#include <gtest/gtest.h>

#include <cmath>

#include "vil/twin/reference_line.hpp"

using vil::twin::Point2;
using vil::twin::ReferenceLine;

namespace {

constexpr double kSmoothingM = 5.0;
constexpr double kAwayM = 4.0 * kSmoothingM;

// Points every `step_m` of arc on a circle of radius r_m, from `from` heading `heading_rad`, turning left (r_m > 0)
// or right (r_m < 0) by |angle_rad|.
void add_arc(std::vector<Point2>& pts, double r_m, double angle_rad, double step_m) {
  const Point2 from = pts.back();
  const double h0 =
      pts.size() >= 2 ? std::atan2(from.y_m - pts[pts.size() - 2].y_m, from.x_m - pts[pts.size() - 2].x_m) : 0.0;
  const Point2 centre{from.x_m - r_m * std::sin(h0), from.y_m + r_m * std::cos(h0)};
  const int n = static_cast<int>(std::ceil(std::fabs(angle_rad * r_m) / step_m));
  for (int k = 1; k <= n; ++k) {
    const double h = h0 + std::copysign(angle_rad, r_m) * k / n;
    pts.push_back({centre.x_m + r_m * std::sin(h), centre.y_m - r_m * std::cos(h)});
  }
}

std::vector<Point2> s_bend() {
  std::vector<Point2> pts{{0.0, 0.0}, {0.001, 0.0}};
  add_arc(pts, 80.0, M_PI / 3.0, 1.5);
  add_arc(pts, -120.0, M_PI / 3.0, 1.5);
  return pts;
}

}  // namespace

TEST(ReferenceLine, AnArcsCurvatureIsItsOwnAwayFromItsEnds) {
  std::vector<Point2> pts{{0.0, 0.0}, {0.001, 0.0}};
  add_arc(pts, 100.0, M_PI / 2.0, 2.0);
  const auto line = ReferenceLine::from_points(pts, kSmoothingM);
  ASSERT_TRUE(line.ok()) << line.error().message;
  EXPECT_NEAR(line.value().length_m(), 100.0 * M_PI / 2.0, 0.05);
  for (double s = kAwayM; s <= line.value().length_m() - kAwayM; s += 0.37) {
    EXPECT_NEAR(line.value().curvature_1pm(s), 0.01, 0.01 * 0.01) << "s = " << s;
  }
}

TEST(ReferenceLine, AnSBendsCurvatureIsEachArcsAwayFromTheEndsAndTheTurnover) {
  const auto line = ReferenceLine::from_points(s_bend(), kSmoothingM);
  ASSERT_TRUE(line.ok()) << line.error().message;
  const double turnover_m = 80.0 * M_PI / 3.0;
  for (double s = kAwayM; s <= line.value().length_m() - kAwayM; s += 0.41) {
    if (std::fabs(s - turnover_m) < kAwayM) continue;
    const double analytic = s < turnover_m ? 1.0 / 80.0 : -1.0 / 120.0;
    EXPECT_NEAR(line.value().curvature_1pm(s), analytic, 0.01 * std::fabs(analytic)) << "s = " << s;
  }
}

TEST(ReferenceLine, AKinkedPolylinesCurvatureIsContinuousAndItsIntegralTheHeading) {
  const auto line = ReferenceLine::from_points({{0.0, 0.0}, {50.0, 0.0}, {100.0, 10.0}, {140.0, 5.0}}, kSmoothingM);
  ASSERT_TRUE(line.ok());
  const auto& l = line.value();
  double heading = l.heading_rad(-40.0);
  EXPECT_NEAR(heading, 0.0, 1e-12);
  const double ds = 0.01;
  for (double s = -40.0; s < 180.0; s += ds) {
    const double k0 = l.curvature_1pm(s);
    const double k1 = l.curvature_1pm(s + ds);
    EXPECT_LT(std::fabs(k1 - k0), 0.002 * ds / 0.01) << "s = " << s;
    heading += 0.5 * (k0 + k1) * ds;
  }
  EXPECT_NEAR(heading, std::atan2(-5.0, 40.0), 1e-6);
  EXPECT_NEAR(l.heading_rad(180.0), std::atan2(-5.0, 40.0), 1e-12);
}

TEST(ReferenceLine, PointsMapToTheFrameAndBack) {
  const auto line = ReferenceLine::from_points(s_bend(), kSmoothingM);
  ASSERT_TRUE(line.ok());
  const auto& l = line.value();
  for (double s = -10.0; s <= l.length_m() + 10.0; s += 3.3) {
    for (double d : {-3.5, 0.0, 1.75, 5.25, 8.0}) {
      const auto p = l.project(l.to_xy(s, d));
      EXPECT_NEAR(p.s_m, s, 1e-6) << "s = " << s << ", d = " << d;
      EXPECT_NEAR(p.d_m, d, 1e-6) << "s = " << s << ", d = " << d;
    }
  }
}

TEST(ReferenceLine, AStraightLineIsOneSegmentMappedExactly) {
  const auto line =
      ReferenceLine::from_points({{10.6, -5.25}, {500.0, -5.25}, {500.0, -5.25}, {4000.0, -5.25}}, kSmoothingM);
  ASSERT_TRUE(line.ok());
  const auto& l = line.value();
  EXPECT_EQ(l.length_m(), 4000.0 - 10.6);
  EXPECT_EQ(l.heading_rad(1234.5), 0.0);
  EXPECT_EQ(l.curvature_1pm(1234.5), 0.0);
  const auto p = l.project({3210.123, -1.3});
  EXPECT_EQ(p.s_m, 3210.123 - 10.6);
  EXPECT_EQ(p.d_m, -1.3 - -5.25);
  const auto q = l.to_xy(777.7, 2.5);
  EXPECT_EQ(q.x_m, 10.6 + 777.7);
  EXPECT_EQ(q.y_m, -5.25 + 2.5);
  const auto behind = l.project({0.0, -5.25});
  EXPECT_EQ(behind.s_m, 0.0 - 10.6);
}

TEST(ReferenceLine, TooFewPointsOrNoSmoothingIsRefused) {
  const auto one = ReferenceLine::from_points({{1.0, 2.0}, {1.0, 2.0}}, kSmoothingM);
  ASSERT_FALSE(one.ok());
  EXPECT_NE(one.error().message.find("fewer than two distinct"), std::string::npos) << one.error().message;
  const auto flat = ReferenceLine::from_points({{0.0, 0.0}, {1.0, 0.0}}, 0.0);
  ASSERT_FALSE(flat.ok());
  EXPECT_NE(flat.error().message.find("smoothing"), std::string::npos) << flat.error().message;
}
