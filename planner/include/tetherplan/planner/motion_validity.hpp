// Validity of a straight motion of the UAV (the contract's scene rules), without OMPL: the
// planner's MotionValidator and the final dense re-check both stand on these functions.
//
// A motion a -> b is valid when every point of the segment is valid (tether length, singular
// cone, min_height, the UAV's sphere clear of every obstacle) and the triangle (reel, a, b) that
// the straight tether sweeps touches no obstacle.
#pragma once

#include <optional>

#include "tetherplan/model/polyline.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

// The tether's sweep is checked as a fan of straight tethers whose tips are at most this far
// apart along the motion, each against the obstacle grown by half of it, which is conservative:
// a triangle that touches an obstacle is never passed (tests/planner/motion_validity_test.cpp).
inline constexpr double kTetherSweepResolutionM = 0.02;
// The UAV's sphere is swept by sphere tracing on the exact obstacle distance; clearances below
// this count as contact.
inline constexpr double kContactToleranceM = 1e-3;

// Exact or conservative (see above) check of the motion a -> b; the first violation found, or
// nothing if the motion is valid.
std::optional<Violation> CheckMotion(const Scene& scene, const Vec3& a, const Vec3& b,
                                     Report report = Report::kWithMessage);

// Whether the straight segment enters the singular cone (exact: a quadratic in the parameter).
bool SegmentEntersCone(const Scene& scene, const Vec3& a, const Vec3& b);

// The final re-check of a reference polyline: every point every `step_m` along it (CheckPoint,
// which includes the straight tether to that point) and every leg (CheckMotion).  Returns the
// arc length and the violation of the first failure.
struct RecheckFailure {
  double arc_length_m = 0.0;
  Vec3 point = Vec3::Zero();
  Violation violation;
};
std::optional<RecheckFailure> DenseRecheck(const Scene& scene, const model::Polyline& path, double step_m = 0.01);

}  // namespace tetherplan::planner
