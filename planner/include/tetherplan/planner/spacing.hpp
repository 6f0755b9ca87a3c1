// Waypoint spacing along a Cartesian path.  Uniform spacing is the paper's: keep every corner
// and split each leg into max(1, round(h_leg / H)) equal parts, h_leg being the leg's horizontal
// projection (its 3-D length when it has none).
#pragma once

#include <string>
#include <vector>

#include "tetherplan/model/polyline.hpp"

namespace tetherplan::planner {

// The paper's five waypoint intervals (Sec. IV, Fig. 8-11): its uniform densities, the optimiser's
// uniform candidates and the suites' plans.
inline constexpr double kPaperIntervalsM[] = {0.2, 0.5, 1.0, 1.5, 3.0};

// The number of equal parts the paper's rule splits a leg a->b into for interval H.
int UniformParts(const model::Vec3& a, const model::Vec3& b, double interval_m);

// Corners plus the intermediate points of the uniform rule.  interval_m > 0.
model::Polyline UniformSpacing(const model::Polyline& corners, double interval_m);

// Removes consecutive points closer than tolerance_m (keeping the first of each run; the last
// point of the path is kept and the one before it dropped instead).  Returns the indices (in the
// input) of the points dropped, for warnings.
std::vector<int> MergeNearDuplicates(model::Polyline& points, double tolerance_m = 1e-6);

struct SpacingSpec {
  enum class Kind { kOptimized, kUniform } kind = Kind::kOptimized;
  double interval_m = 0.0;  // for kUniform
};
// Parses "optimized" or "uniform:H" (H > 0, finite, in metres); throws Error(kUsage).
SpacingSpec ParseSpacingSpec(const std::string& text);

}  // namespace tetherplan::planner
