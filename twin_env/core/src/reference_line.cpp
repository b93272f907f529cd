#include "vil/twin/reference_line.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace vil::twin {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSamePointM = 1e-6;
constexpr double kCollinearRad = 1e-9;
// Beyond this many widths a shape point's turn is all (or none) of the heading.
constexpr double kKernelReach = 8.0;
constexpr int kProjectionIterations = 20;
constexpr double kProjectionToleranceM = 1e-10;

double turn_between(Point2 a, Point2 b, Point2 c) {
  const double h1 = std::atan2(b.y_m - a.y_m, b.x_m - a.x_m);
  const double h2 = std::atan2(c.y_m - b.y_m, c.x_m - b.x_m);
  return std::remainder(h2 - h1, 2.0 * kPi);
}

std::vector<Point2> simplified(const std::vector<Point2>& points) {
  std::vector<Point2> kept;
  for (const Point2& p : points) {
    if (!kept.empty() && std::hypot(p.x_m - kept.back().x_m, p.y_m - kept.back().y_m) < kSamePointM) continue;
    while (kept.size() >= 2 && std::fabs(turn_between(kept[kept.size() - 2], kept.back(), p)) < kCollinearRad) {
      kept.pop_back();
    }
    kept.push_back(p);
  }
  return kept;
}

}  // namespace

ReferenceLine::ReferenceLine() : points_{{0.0, 0.0}, {1.0, 0.0}}, station_m_{0.0, 1.0}, segment_rad_{0.0} {}

core::Result<ReferenceLine> ReferenceLine::from_points(const std::vector<Point2>& points, double smoothing_m) {
  if (!(smoothing_m > 0.0)) {
    return core::make_error("reference line: smoothing " + std::to_string(smoothing_m) + " m (must be above 0)");
  }
  ReferenceLine line;
  line.points_ = simplified(points);
  if (line.points_.size() < 2) {
    return core::make_error("reference line: " + std::to_string(points.size()) +
                            " shape points, fewer than two distinct ones");
  }
  line.smoothing_m_ = smoothing_m;
  line.station_m_ = {0.0};
  line.segment_rad_.clear();
  for (std::size_t k = 1; k < line.points_.size(); ++k) {
    const Point2 a = line.points_[k - 1];
    const Point2 b = line.points_[k];
    line.station_m_.push_back(line.station_m_.back() + std::hypot(b.x_m - a.x_m, b.y_m - a.y_m));
    const double h = std::atan2(b.y_m - a.y_m, b.x_m - a.x_m);
    const double prev = line.segment_rad_.empty() ? h : line.segment_rad_.back();
    line.segment_rad_.push_back(prev + std::remainder(h - prev, 2.0 * kPi));
  }
  return line;
}

// The first shape point (index into station_m_, 1 .. n-2) whose turn can still reach s.
std::size_t ReferenceLine::first_turn_near(double s_m) const {
  const auto it = std::lower_bound(station_m_.begin() + 1, station_m_.end() - 1, s_m - kKernelReach * smoothing_m_);
  return static_cast<std::size_t>(it - station_m_.begin());
}

double ReferenceLine::heading_rad(double s_m) const {
  const std::size_t first = first_turn_near(s_m);
  double h = segment_rad_[first - 1];
  for (std::size_t i = first; i < segment_rad_.size(); ++i) {
    const double u = (s_m - station_m_[i]) / smoothing_m_;
    if (u < -kKernelReach) break;
    h += (segment_rad_[i] - segment_rad_[i - 1]) * 0.5 * std::erfc(-u / std::sqrt(2.0));
  }
  return h;
}

double ReferenceLine::curvature_1pm(double s_m) const {
  double k = 0.0;
  for (std::size_t i = first_turn_near(s_m); i < segment_rad_.size(); ++i) {
    const double u = (s_m - station_m_[i]) / smoothing_m_;
    if (u < -kKernelReach) break;
    k += (segment_rad_[i] - segment_rad_[i - 1]) * std::exp(-0.5 * u * u) / (smoothing_m_ * std::sqrt(2.0 * kPi));
  }
  return k;
}

std::size_t ReferenceLine::segment_at(double s_m) const {
  const auto it = std::upper_bound(station_m_.begin() + 1, station_m_.end() - 1, s_m);
  return static_cast<std::size_t>(it - station_m_.begin()) - 1;
}

// Before s = 0 and past the end, on the end segment's own formula, so that a
// one-segment line maps every s as p0 + s·t.
Point2 ReferenceLine::centre_at(double s_m) const {
  const std::size_t k = segment_at(s_m);
  const Point2 a = points_[k];
  const Point2 b = points_[k + 1];
  const double len = station_m_[k + 1] - station_m_[k];
  const double along = s_m - station_m_[k];
  return {a.x_m + along * ((b.x_m - a.x_m) / len), a.y_m + along * ((b.y_m - a.y_m) / len)};
}

Point2 ReferenceLine::to_xy(double s_m, double d_m) const {
  const Point2 c = centre_at(s_m);
  const double h = heading_rad(s_m);
  return {c.x_m - d_m * std::sin(h), c.y_m + d_m * std::cos(h)};
}

double ReferenceLine::nearest_station_m(Point2 p) const {
  double best_s = 0.0;
  double best_d2 = INFINITY;
  const std::size_t last = points_.size() - 2;
  for (std::size_t k = 0; k <= last; ++k) {
    const Point2 a = points_[k];
    const Point2 b = points_[k + 1];
    const double len = station_m_[k + 1] - station_m_[k];
    double along = (p.x_m - a.x_m) * ((b.x_m - a.x_m) / len) + (p.y_m - a.y_m) * ((b.y_m - a.y_m) / len);
    if (k > 0) along = std::max(along, 0.0);
    if (k < last) along = std::min(along, len);
    const double s = station_m_[k] + along;
    const Point2 c = centre_at(s);
    const double d2 = (p.x_m - c.x_m) * (p.x_m - c.x_m) + (p.y_m - c.y_m) * (p.y_m - c.y_m);
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s;
    }
  }
  return best_s;
}

// The station whose smoothed normal passes through p: Newton on the
// along-track residual from the nearest point of the polyline. Where the
// smoothed heading is the segment's own (a straight line) that point is it.
ReferenceLine::Projection ReferenceLine::project(Point2 p) const {
  double s = nearest_station_m(p);
  for (int i = 0; i < kProjectionIterations; ++i) {
    const double h = heading_rad(s);
    const double off = h - segment_rad_[segment_at(s)];
    if (off == 0.0) break;
    const Point2 c = centre_at(s);
    const double along = (p.x_m - c.x_m) * std::cos(h) + (p.y_m - c.y_m) * std::sin(h);
    const double across = -(p.x_m - c.x_m) * std::sin(h) + (p.y_m - c.y_m) * std::cos(h);
    const double slope = std::max(std::cos(off) - across * curvature_1pm(s), 0.1);
    const double step = along / slope;
    s += step;
    if (std::fabs(step) < kProjectionToleranceM) break;
  }
  const Point2 c = centre_at(s);
  const double h = heading_rad(s);
  return {s, -(p.x_m - c.x_m) * std::sin(h) + (p.y_m - c.y_m) * std::cos(h)};
}

}  // namespace vil::twin
