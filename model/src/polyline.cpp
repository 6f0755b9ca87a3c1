#include "tetherplan/model/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tetherplan::model {

double ArcLength(const Polyline& points) {
  double s = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) s += (points[i] - points[i - 1]).norm();
  return s;
}

Polyline ResampleByArcLength(const Polyline& points, double step_m) {
  Polyline out;
  if (points.empty() || !(step_m > 0.0)) return out;
  out.push_back(points.front());
  double carried = 0.0;  // arc length walked since the last emitted sample
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec3 a = points[i - 1], b = points[i];
    const double seg = (b - a).norm();
    if (seg <= 0.0) continue;
    double along = step_m - carried;  // position of the next sample on this segment
    while (along <= seg) {
      out.push_back(a + (b - a) * (along / seg));
      along += step_m;
    }
    carried = seg - (along - step_m);
  }
  if (carried > 1e-12) out.push_back(points.back());
  return out;
}

double DistanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double DistanceToPolyline(const Vec3& p, const Polyline& polyline) {
  if (polyline.empty()) return std::numeric_limits<double>::infinity();
  if (polyline.size() == 1) return (p - polyline.front()).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < polyline.size(); ++i)
    best = std::min(best, DistanceToSegment(p, polyline[i - 1], polyline[i]));
  return best;
}

PolylineDistance::PolylineDistance(const Polyline& polyline) : polyline_(polyline) {
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    middle_.push_back(0.5 * (polyline[i - 1] + polyline[i]));
    radius_.push_back(0.5 * (polyline[i] - polyline[i - 1]).norm());
  }
}

double PolylineDistance::operator()(const Vec3& p) {
  if (polyline_.size() < 2) return DistanceToPolyline(p, polyline_);
  // As DistanceToPolyline's std::min: a segment replaces the least only when strictly nearer (a
  // NaN never does).  A skipped segment is at least |p - middle| - radius away, and that exceeds
  // the least by more than any rounding of the distances (1 um here, metres there).
  constexpr double kSlackM = 1e-6;
  double best = std::numeric_limits<double>::infinity();
  auto measure = [&](std::size_t i) {
    const double d = DistanceToSegment(p, polyline_[i], polyline_[i + 1]);
    if (d < best) {
      best = d;
      hint_ = i;
    }
  };
  const std::size_t start = std::min(hint_, middle_.size() - 1);
  measure(start);
  for (std::size_t i = 0; i < middle_.size(); ++i) {
    if (i == start) continue;
    const double reach = best + radius_[i] + kSlackM;
    if ((p - middle_[i]).squaredNorm() > reach * reach) continue;
    measure(i);
  }
  return best;
}

}  // namespace tetherplan::model
