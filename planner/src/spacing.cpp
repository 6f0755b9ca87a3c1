#include "tetherplan/planner/spacing.hpp"

#include <algorithm>
#include <cmath>

#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"

namespace tetherplan::planner {

int UniformParts(const model::Vec3& a, const model::Vec3& b, double interval_m) {
  const model::Vec3 d = b - a;
  double h = std::hypot(d.x(), d.z());  // horizontal projection, as the paper counts intervals
  if (h <= 0.0) h = d.norm();
  const double parts = std::round(h / interval_m);
  // Bounded so that a tiny interval cannot ask for billions of points.
  return static_cast<int>(std::clamp(parts, 1.0, 1e6));
}

model::Polyline UniformSpacing(const model::Polyline& corners, double interval_m) {
  model::Polyline out;
  if (corners.empty()) return out;
  out.push_back(corners.front());
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const model::Vec3 a = corners[i - 1], b = corners[i];
    const int n = UniformParts(a, b, interval_m);
    for (int k = 1; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
    out.push_back(b);  // the corner itself, exactly
  }
  return out;
}

std::vector<int> MergeNearDuplicates(model::Polyline& points, double tolerance_m) {
  std::vector<int> dropped;
  if (points.size() < 2) return dropped;
  model::Polyline kept{points.front()};
  std::vector<int> kept_index{0};
  for (std::size_t i = 1; i < points.size(); ++i) {
    if ((points[i] - kept.back()).norm() <= tolerance_m) {
      if (i + 1 == points.size() && kept.size() > 1) {
        // The path's end is kept exactly: drop the near-duplicate before it instead.
        dropped.push_back(kept_index.back());
        kept.back() = points[i];
        kept_index.back() = static_cast<int>(i);
      } else {
        dropped.push_back(static_cast<int>(i));
      }
      continue;
    }
    kept.push_back(points[i]);
    kept_index.push_back(static_cast<int>(i));
  }
  points = kept;
  return dropped;
}

SpacingSpec ParseSpacingSpec(const std::string& text) {
  SpacingSpec spec;
  if (text == "optimized") return spec;
  const std::string prefix = "uniform:";
  if (text.rfind(prefix, 0) == 0) {
    double h = 0.0;
    const std::string value = text.substr(prefix.size());
    if (ParseFiniteDouble(value, &h) != NumberStatus::kOk || !(h > 0.0))
      throw Error(ErrorKind::kUsage,
                  "--spacing: interval '" + value + "' must be a finite number of metres > 0 (e.g. uniform:0.5)");
    if (h < 0.01) throw Error(ErrorKind::kUsage, "--spacing: interval " + value + " m is below the limit of 0.01 m");
    spec.kind = SpacingSpec::Kind::kUniform;
    spec.interval_m = h;
    return spec;
  }
  throw Error(ErrorKind::kUsage,
              "--spacing: '" + text + "' is not optimized or uniform:H (H in metres, e.g. uniform:0.5)");
}

}  // namespace tetherplan::planner
