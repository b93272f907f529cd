#include "vil/twin/geodesy.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace vil::twin {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84F = 1.0 / 298.257223563;
constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);

// The meridional and prime-vertical radii of curvature at a latitude.
std::pair<double, double> radii_m(double lat_deg) {
  const double s = std::sin(lat_deg * kDegToRad);
  const double w = 1.0 - kWgs84E2 * s * s;
  return {kWgs84A * (1.0 - kWgs84E2) / (w * std::sqrt(w)), kWgs84A / std::sqrt(w)};
}

double determinant(const GeoAnchor& a) {
  return a.de_dx * a.dn_dy - a.de_dy * a.dn_dx;
}

}  // namespace

Point2 local_east_north_m(LatLon origin, LatLon p) {
  const auto [m, n] = radii_m(origin.lat_deg);
  return {(p.lon_deg - origin.lon_deg) * kDegToRad * n * std::cos(origin.lat_deg * kDegToRad),
          (p.lat_deg - origin.lat_deg) * kDegToRad * m};
}

LatLon offset_by_east_north_m(LatLon origin, Point2 en) {
  const auto [m, n] = radii_m(origin.lat_deg);
  return {origin.lat_deg + en.y_m / m / kDegToRad,
          origin.lon_deg + en.x_m / (n * std::cos(origin.lat_deg * kDegToRad)) / kDegToRad};
}

core::Result<RouteGeodesy> RouteGeodesy::from_anchors(std::vector<GeoAnchor> anchors) {
  if (anchors.empty()) return core::make_error("geodesy: no anchor points");
  for (std::size_t k = 0; k < anchors.size(); ++k) {
    if (!(std::fabs(determinant(anchors[k])) > 1e-9)) {
      return core::make_error("geodesy: anchor " + std::to_string(k) + " has a singular plane-to-east/north map");
    }
  }
  RouteGeodesy g;
  g.anchors_ = std::move(anchors);
  return g;
}

const GeoAnchor& RouteGeodesy::nearest(Point2 xy) const {
  const GeoAnchor* best = &anchors_.front();
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const auto& a : anchors_) {
    const double d2 = (a.xy.x_m - xy.x_m) * (a.xy.x_m - xy.x_m) + (a.xy.y_m - xy.y_m) * (a.xy.y_m - xy.y_m);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = &a;
    }
  }
  return *best;
}

const GeoAnchor& RouteGeodesy::nearest(LatLon geo) const {
  const GeoAnchor* best = &anchors_.front();
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const auto& a : anchors_) {
    const Point2 en = local_east_north_m(a.geo, geo);
    const double d2 = en.x_m * en.x_m + en.y_m * en.y_m;
    if (d2 < best_d2) {
      best_d2 = d2;
      best = &a;
    }
  }
  return *best;
}

LatLon RouteGeodesy::to_geodetic(const GeoAnchor& a, Point2 xy) {
  const double dx = xy.x_m - a.xy.x_m, dy = xy.y_m - a.xy.y_m;
  return offset_by_east_north_m(a.geo, {a.de_dx * dx + a.de_dy * dy, a.dn_dx * dx + a.dn_dy * dy});
}

LatLon RouteGeodesy::to_geodetic(Point2 xy) const {
  return to_geodetic(nearest(xy), xy);
}

Point2 RouteGeodesy::to_plane(LatLon geo) const {
  const GeoAnchor& a = nearest(geo);
  const Point2 en = local_east_north_m(a.geo, geo);
  const double det = determinant(a);
  return {a.xy.x_m + (a.dn_dy * en.x_m - a.de_dy * en.y_m) / det,
          a.xy.y_m + (-a.dn_dx * en.x_m + a.de_dx * en.y_m) / det};
}

RouteGeodesy::Fix RouteGeodesy::fix(Point2 xy, double plane_heading_rad) const {
  const GeoAnchor& a = nearest(xy);
  const double cx = std::cos(plane_heading_rad), cy = std::sin(plane_heading_rad);
  const double east = a.de_dx * cx + a.de_dy * cy, north = a.dn_dx * cx + a.dn_dy * cy;
  const double course = std::atan2(east, north);
  return {to_geodetic(a, xy), course < 0.0 ? course + 2.0 * kPi : course};
}

}  // namespace vil::twin
