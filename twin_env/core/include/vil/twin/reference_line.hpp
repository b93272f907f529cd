#pragma once

#include <vector>

#include "vil/core/result.hpp"

namespace vil::twin {

struct Point2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

// A route's reference line: a polyline in SUMO's plane (the centre line of
// its lanes, shape points as SUMO writes them) with the station s along it
// and, for each point, a lateral offset d (left positive). A polyline's
// heading jumps at every shape point, so the line's heading and curvature
// are the polyline's turning smoothed with a Gaussian of width `smoothing_m`
// along s: each shape point turning by dθ adds dθ·g(s − s_i) to the
// curvature and dθ·Φ((s − s_i)/σ) to the heading. The curvature is then
// continuous, its integral the heading, and an arc's curvature its own away
// from the arc's ends. Offsets are measured along the smoothed normal, so a
// pose a few metres off the line moves continuously through a shape point.
// Before s = 0 and past the end the line goes on straight along its end
// segments. Collinear shape points are dropped: a straight route is one
// segment, whose mapping is x − x0 and y − y0 to the last bit.
class ReferenceLine {
 public:
  struct Projection {
    double s_m = 0.0;
    double d_m = 0.0;
  };

  // The x axis from the origin.
  ReferenceLine();
  // Needs two distinct points and a smoothing width above zero.
  static core::Result<ReferenceLine> from_points(const std::vector<Point2>& points, double smoothing_m);

  double length_m() const { return station_m_.back(); }
  double heading_rad(double s_m) const;
  double curvature_1pm(double s_m) const;
  Point2 to_xy(double s_m, double d_m) const;
  Projection project(Point2 p) const;

 private:
  std::size_t segment_at(double s_m) const;
  std::size_t first_turn_near(double s_m) const;
  Point2 centre_at(double s_m) const;
  double nearest_station_m(Point2 p) const;

  std::vector<Point2> points_;
  std::vector<double> station_m_;    // of each point
  std::vector<double> segment_rad_;  // heading of each segment, unwrapped
  double smoothing_m_ = 1.0;
};

}  // namespace vil::twin
