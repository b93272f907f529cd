#include <gtest/gtest.h>

#include <cmath>

#include "vil/twin/geodesy.hpp"

using vil::twin::GeoAnchor;
using vil::twin::LatLon;
using vil::twin::Point2;
using vil::twin::RouteGeodesy;

namespace {

// A grid like UTM's near Richmond, California: scale 0.9996, the grid's
// north 0.6 degrees off true north. Anchors every 50 m along a 1 km line.
constexpr double kScale = 0.9996;
constexpr double kConvergenceRad = 0.6 * M_PI / 180.0;
const LatLon kOrigin{37.9137, -122.3346};

LatLon truth(Point2 xy) {
  const double c = std::cos(kConvergenceRad), s = std::sin(kConvergenceRad);
  const double e = kScale * (c * xy.x_m - s * xy.y_m), n = kScale * (s * xy.x_m + c * xy.y_m);
  return vil::twin::offset_by_east_north_m(kOrigin, {e, n});
}

RouteGeodesy grid() {
  std::vector<GeoAnchor> anchors;
  const double c = std::cos(kConvergenceRad), s = std::sin(kConvergenceRad);
  for (int k = 0; k <= 20; ++k) {
    const Point2 xy{50.0 * k, 0.2 * 50.0 * k};
    anchors.push_back({xy, truth(xy), kScale * c, -kScale * s, kScale * s, kScale * c});
  }
  auto g = RouteGeodesy::from_anchors(anchors);
  EXPECT_TRUE(g.ok());
  return g.value();
}

}  // namespace

TEST(Geodesy, EastNorthMetresRoundTripOnTheEllipsoid) {
  const LatLon p = vil::twin::offset_by_east_north_m(kOrigin, {30.0, -40.0});
  const Point2 en = vil::twin::local_east_north_m(kOrigin, p);
  EXPECT_NEAR(en.x_m, 30.0, 1e-9);
  EXPECT_NEAR(en.y_m, -40.0, 1e-9);
  // A degree of latitude here is about 111 km.
  const Point2 degree = vil::twin::local_east_north_m(kOrigin, {kOrigin.lat_deg + 1e-3, kOrigin.lon_deg});
  EXPECT_NEAR(degree.y_m, 111.0, 0.1);
}

TEST(Geodesy, AFixConvertsToThePlaneAndBackWithinATenthOfAMetre) {
  const RouteGeodesy g = grid();
  for (double x = -20.0; x <= 1020.0; x += 37.0) {
    for (double off : {-8.0, 0.0, 3.5, 10.0}) {
      const Point2 xy{x, 0.2 * x + off};
      const LatLon geo = g.to_geodetic(xy);
      const Point2 en = vil::twin::local_east_north_m(truth(xy), geo);
      EXPECT_LT(std::hypot(en.x_m, en.y_m), 0.1) << "x = " << x << ", off = " << off;
      const Point2 back = g.to_plane(geo);
      EXPECT_NEAR(back.x_m, xy.x_m, 1e-3);
      EXPECT_NEAR(back.y_m, xy.y_m, 1e-3);
    }
  }
}

TEST(Geodesy, ACourseIsFromTrueNorthThroughTheGridsConvergence) {
  const RouteGeodesy g = grid();
  // Due grid east is true east turned by the convergence.
  EXPECT_NEAR(g.fix({100.0, 20.0}, 0.0).course_rad, M_PI / 2.0 - kConvergenceRad, 1e-9);
  EXPECT_NEAR(g.fix({100.0, 20.0}, M_PI / 2.0).course_rad, 2.0 * M_PI - kConvergenceRad, 1e-9);
}

TEST(Geodesy, NoAnchorOrASingularOneIsRefused) {
  EXPECT_FALSE(RouteGeodesy::from_anchors({}).ok());
  GeoAnchor flat;
  flat.de_dx = flat.de_dy = flat.dn_dx = flat.dn_dy = 0.0;
  const auto r = RouteGeodesy::from_anchors({flat});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("singular"), std::string::npos);
}
