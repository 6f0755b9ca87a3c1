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

}  // namespace tetherplan::model
