#pragma once

#include <vector>

#include "vil/core/result.hpp"
#include "vil/twin/reference_line.hpp"

namespace vil::twin {

struct LatLon {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

// East and north metres of `p` from `origin` on the WGS84 ellipsoid, with
// its radii of curvature at the origin: within a millimetre over the few
// metres between a route's anchors.
Point2 local_east_north_m(LatLon origin, LatLon p);
LatLon offset_by_east_north_m(LatLon origin, Point2 east_north_m);

// A network's projection (its <location>) where the route runs: at points
// of the route, SUMO's plane coordinates, their geodetic place, and the
// Jacobian from the plane's metres to local east/north metres (the
// projection's scale and grid convergence there). Between anchors the map
// is linear about the nearest one.
struct GeoAnchor {
  Point2 xy;
  LatLon geo;
  double de_dx = 1.0, de_dy = 0.0, dn_dx = 0.0, dn_dy = 1.0;
};

class RouteGeodesy {
 public:
  // Needs at least one anchor, each Jacobian invertible.
  static core::Result<RouteGeodesy> from_anchors(std::vector<GeoAnchor> anchors);

  LatLon to_geodetic(Point2 xy) const;
  Point2 to_plane(LatLon geo) const;

  // A pose of the plane as a receiver gives it: its geodetic place and its
  // heading (mathematical radians in the plane) as a course from true
  // north, clockwise, in [0, 2 pi).
  struct Fix {
    LatLon geo;
    double course_rad = 0.0;
  };
  Fix fix(Point2 xy, double plane_heading_rad) const;

 private:
  const GeoAnchor& nearest(Point2 xy) const;
  static LatLon to_geodetic(const GeoAnchor& a, Point2 xy);
  const GeoAnchor& nearest(LatLon geo) const;
  std::vector<GeoAnchor> anchors_;
};

}  // namespace vil::twin
