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

}  // namespace tetherplan::model
