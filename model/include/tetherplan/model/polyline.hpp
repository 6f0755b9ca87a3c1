// Polyline geometry shared by the metrics, the spacing and the planner: arc length, resampling
// at a fixed arc-length step, and the distance from a point to the nearest point of a polyline.
#pragma once

#include <vector>

#include "tetherplan/model/kinematics.hpp"

namespace tetherplan::model {

using Polyline = std::vector<Vec3>;

double ArcLength(const Polyline& points);

// Points every `step_m` of arc length from the first point, plus the last point when the
// remainder is positive.  Zero-length input gives the first point alone.
Polyline ResampleByArcLength(const Polyline& points, double step_m);

// Distance from p to the closed segment [a, b] (a == b allowed).
double DistanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b);

// Distance from p to the nearest point of the polyline (a single point allowed).
double DistanceToPolyline(const Vec3& p, const Polyline& polyline);

// DistanceToPolyline for many points against one polyline (the cross-track error's samples, one
// every 5 cm, against a reference of up to hundreds of segments), the same value bit for bit:
// the search starts at the segment nearest the point before, and a segment whose bounding sphere
// is farther than the nearest found so far is not measured (it cannot be nearer, so the least is
// unchanged).  Holds a reference to `polyline`, which must outlive it.
class PolylineDistance {
 public:
  explicit PolylineDistance(const Polyline& polyline);
  double operator()(const Vec3& p);

 private:
  const Polyline& polyline_;
  std::vector<Vec3> middle_;
  std::vector<double> radius_;  // half of each segment's length
  std::size_t hint_ = 0;        // the segment nearest the last point
};

}  // namespace tetherplan::model
