#include "tetherplan/planner/motion_validity.hpp"

#include "text_util.hpp"

#include <algorithm>
#include <cmath>

namespace tetherplan::planner {

namespace {

std::string Num(double v) { return internal::FormatNumber(v); }

}  // namespace

bool SegmentEntersCone(const Scene& scene, const Vec3& a, const Vec3& b) {
  // Inside the cone: y > 0 and x^2 + z^2 < (y tan(kappa))^2.  Along p(t) = a + t d the difference
  // g(t) = (tan(kappa) y)^2 - (x^2 + z^2) is a quadratic; the segment enters the cone if g > 0
  // somewhere in [0, 1] with y > 0 there.
  const double k = std::tan(scene.singular_cone_half_angle_deg * model::kDegToRad);
  const Vec3 d = b - a;
  const double qa = k * k * d.y() * d.y() - d.x() * d.x() - d.z() * d.z();
  const double qb = 2.0 * (k * k * a.y() * d.y() - a.x() * d.x() - a.z() * d.z());
  const double qc = k * k * a.y() * a.y() - a.x() * a.x() - a.z() * a.z();
  auto inside = [&](double t) {
    if (t < 0.0 || t > 1.0) return false;
    const Vec3 p = a + t * d;
    return p.y() > 0.0 && scene.cone().Contains(p);
  };
  if (inside(0.0) || inside(1.0)) return true;
  // Candidates: the vertex of the parabola and, to be safe against rounding, the midpoints
  // between the roots (g > 0 between them when qa < 0).
  if (std::abs(qa) > 1e-300) {
    const double vertex = -qb / (2.0 * qa);
    if (inside(vertex)) return true;
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc > 0.0) {
      const double s = std::sqrt(disc);
      const double r0 = (-qb - s) / (2.0 * qa), r1 = (-qb + s) / (2.0 * qa);
      const double lo = std::max(0.0, std::min(r0, r1)), hi = std::min(1.0, std::max(r0, r1));
      if (lo < hi && (inside(0.5 * (lo + hi)) || inside(lo + 1e-9 * (hi - lo)) || inside(hi - 1e-9 * (hi - lo))))
        return true;
      // qa > 0: g > 0 outside the roots; the ends were already checked.
    }
  } else if (std::abs(qb) > 1e-300) {
    const double root = -qc / qb;
    if (inside(std::clamp(root + 1e-9, 0.0, 1.0)) || inside(std::clamp(root - 1e-9, 0.0, 1.0))) return true;
  }
  return false;
}

namespace {

// The cone's and the ground's tracking margins along a -> b, by sphere tracing (the margin is
// Lipschitz with its slope: the steps are scaled by step_scale).
std::optional<Violation> CheckTrackingMargins(const Scene& scene, const Vec3& a, const Vec3& b, double step_scale,
                                              Report report) {
  const Vec3 d = b - a;
  const double length = d.norm();
  const TrackingMargin& tracking = scene.tracking;
  // The cone's tracking margin: sphere tracing on the exact distance to the cone, less the margin.
  for (double s = 0.0;;) {
    const Vec3 p = a + d * (s / length);
    const double gap = scene.cone().SignedDistance(p) - tracking.At(p);
    if (gap < kContactToleranceM)
      return MakeViolation(report, Violation::Kind::kSingularCone, [&] {
        return std::string("the motion comes within " + Num(std::max(0.0, gap + tracking.At(p))) +
                           " m of the singular cone < tracking margin " + Num(tracking.At(p)) + " m");
      });
    if (s >= length) break;
    s = std::min(length, s + step_scale * gap);
  }
  // The ground's: the sphere kept uav_radius + margin above y = 0 (sphere tracing on the height).
  for (double s = 0.0;;) {
    const Vec3 p = a + d * (s / length);
    const double gap = p.y() - tracking.ground_y_m - scene.uav_radius_m - tracking.At(p);
    if (gap < kContactToleranceM)
      return MakeViolation(report, Violation::Kind::kMinHeight, [&] {
        return std::string("the motion comes within " + Num(std::max(0.0, p.y())) + " m of the ground < uav_radius " +
                           Num(scene.uav_radius_m) + " m + tracking margin " + Num(tracking.At(p)) + " m");
      });
    if (s >= length) break;
    s = std::min(length, s + step_scale * gap);
  }
  return std::nullopt;
}

// One obstacle against the motion a -> b: the UAV's sphere along the segment, the tether's sweep.
std::optional<Violation> CheckObstacle(const Scene& scene, const Obstacle& o, int index, const Vec3& a, const Vec3& b,
                                       double step_scale, Report report) {
  const Vec3 d = b - a;
  const double length = d.norm();
  const TrackingMargin& tracking = scene.tracking;
  auto name = [index] { return "obstacles[" + std::to_string(index) + "]"; };
  // The UAV's sphere: sphere tracing on the exact (1-Lipschitz) distance to the obstacle, less
  // the tracking margin (Lipschitz with its slope: the step is scaled down when it is active).
  if (length > 0.0) {
    double s = 0.0;
    while (true) {
      const Vec3 p = a + d * (s / length);
      const double margin = tracking.active() ? tracking.From(p, index) : 0.0;
      const double clearance = o.Distance(p) - scene.uav_radius_m - margin;
      if (clearance < kContactToleranceM)
        return MakeViolation(report, Violation::Kind::kObstacle, [&] {
          return std::string(
              "the motion brings the UAV within " + Num(std::max(0.0, clearance + scene.uav_radius_m + margin)) +
              " m of " + name() + " < uav_radius " + Num(scene.uav_radius_m) + " m" +
              (margin > 0.0 ? " + tracking margin " + Num(margin) + " m" : std::string()) +
              // A point this close is valid (CheckPoint), but a motion must keep the
              // tolerance its sphere tracing steps by: say so, or the message reads
              // as if 0.2505 < 0.25.
              (clearance >= 0.0 ? " + the motion check's contact tolerance " + Num(kContactToleranceM) + " m"
                                : std::string()));
        });
      if (s >= length) break;
      s = std::min(length, s + step_scale * clearance);
    }
  }
  // The tether's sweep: a fan of tethers, tips at most kTetherSweepResolutionM apart, against
  // the obstacle grown by half that (every point of the triangle is that close to a fan line),
  // and by the tracking margin at the tip.
  const Obstacle grown = o.Grown(0.5 * kTetherSweepResolutionM);
  const int fans = 1 + static_cast<int>(std::ceil(length / kTetherSweepResolutionM));
  for (int k = 0; k <= fans; ++k) {
    const Vec3 tip = a + d * (static_cast<double>(k) / fans);
    // The obstacle that holds a virtual reel: the tether leaves it 1 cm off, without a margin.
    const bool margin = tracking.active() && !tracking.TetherExempt(index);
    if (TetherTouches(grown, tip, margin ? tracking.From(tip, index) : 0.0))
      return MakeViolation(report, Violation::Kind::kTether, [&] {
        return std::string("the tether sweeps through " + name() + " during the motion" +
                           (tracking.active() ? " (with the tracking margin)" : ""));
      });
  }
  return std::nullopt;
}

}  // namespace

std::optional<Violation> CheckMotion(const Scene& scene, const Vec3& a, const Vec3& b, Report report) {
  // The ends carry every point-wise limit, the tether to each end included.
  if (auto v = CheckPoint(scene, a, true, report)) return v;
  if (auto v = CheckPoint(scene, b, true, report)) return v;
  // Height is linear and length convex along a segment: the ends settle min_height and
  // max_length.  The minimum length is at the point nearest the reel.
  const Vec3 d = b - a;
  const double len2 = d.squaredNorm();
  if (len2 > 0.0) {
    const double t = std::clamp(-a.dot(d) / len2, 0.0, 1.0);
    const double nearest = (a + t * d).norm();
    if (nearest < scene.min_length_m)
      return Violation{
          Violation::Kind::kMinLength,
          "the motion passes " + Num(nearest) + " m from the reel < min_length " + Num(scene.min_length_m) + " m"};
  }
  if (SegmentEntersCone(scene, a, b))
    return MakeViolation(report, Violation::Kind::kSingularCone, [&] {
      return std::string("the motion passes through the singular cone (elevation > " +
                         Num(90.0 - scene.singular_cone_half_angle_deg) + " deg)");
    });
  const double length = std::sqrt(len2);
  const TrackingMargin& tracking = scene.tracking;
  const double step_scale = tracking.active() ? 1.0 / (1.0 + std::max(0.0, tracking.slope)) : 1.0;
  if (tracking.active() && length > 0.0)
    if (auto v = CheckTrackingMargins(scene, a, b, step_scale, report)) return v;
  // A quick reject per obstacle: the triangle (reel, a, b) holds the UAV's segment and every
  // tether of the motion; if its bounding box stays farther from the obstacle's than anything the
  // checks below can ask for, the obstacle cannot fail them.
  const Vec3 lo = Vec3::Zero().cwiseMin(a).cwiseMin(b), hi = Vec3::Zero().cwiseMax(a).cwiseMax(b);
  const double reach = scene.uav_radius_m + (tracking.active() ? tracking.margin_m + tracking.MostMore() : 0.0) +
                       kTetherSweepResolutionM + kContactToleranceM;
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    Vec3 o_lo, o_hi;
    if (o.type == Obstacle::Type::kBox) {
      o_lo = o.min;
      o_hi = o.max;
    } else {
      o_lo = o.base - Vec3(o.radius, 0.0, o.radius);
      o_hi = o.base + Vec3(o.radius, o.height, o.radius);
    }
    if (((lo.array() - o_hi.array() > reach) || (o_lo.array() - hi.array() > reach)).any()) continue;
    if (auto v = CheckObstacle(scene, o, static_cast<int>(i), a, b, step_scale, report)) return v;
  }
  return std::nullopt;
}

std::optional<RecheckFailure> DenseRecheck(const Scene& scene, const model::Polyline& path, double step_m) {
  double arc = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) {
      const Vec3 a = path[i - 1], b = path[i];
      const double len = (b - a).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
      for (int k = 0; k <= n; ++k) {
        const Vec3 p = a + (b - a) * (static_cast<double>(k) / n);
        if (auto v = CheckPoint(scene, p)) return RecheckFailure{arc + len * k / n, p, *v};
      }
      if (auto v = CheckMotion(scene, a, b)) return RecheckFailure{arc, a, *v};
      arc += len;
    } else if (auto v = CheckPoint(scene, path[0])) {
      return RecheckFailure{0.0, path[0], *v};
    }
  }
  return std::nullopt;
}

}  // namespace tetherplan::planner
