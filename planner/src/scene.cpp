#include "tetherplan/planner/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/tether_chain.hpp"
#include "text_util.hpp"

namespace tetherplan::planner {

namespace {

std::string Num(double v) { return internal::FormatNumber(v); }

// Segment [a, b] against the slab box [lo, hi] (Kay-Kajiya slabs on the parameter t in [0, 1]).
bool SegmentHitsBox(const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    double ta = (lo[i] - a[i]) / d[i], tb = (hi[i] - a[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

Obstacle Obstacle::Box(const Vec3& min, const Vec3& max) {
  Obstacle o;
  o.type = Type::kBox;
  o.min = min;
  o.max = max;
  return o;
}

Obstacle Obstacle::Cylinder(const Vec3& base, double radius, double height) {
  Obstacle o;
  o.type = Type::kCylinder;
  o.base = base;
  o.radius = radius;
  o.height = height;
  return o;
}

double Obstacle::Distance(const Vec3& p) const {
  if (type == Type::kBox) {
    const Vec3 outside = (min - p).cwiseMax(p - max).cwiseMax(Vec3::Zero());
    return outside.norm();
  }
  // Vertical cylinder: radial excess and axial excess combine like a 2-D box.  (sqrt, not hypot:
  // these magnitudes neither overflow nor underflow, and glibc's hypot was a fifth of a contact
  // plan's time.)
  const double dx = p.x() - base.x(), dz = p.z() - base.z();
  const double radial = std::max(std::sqrt(dx * dx + dz * dz) - radius, 0.0);
  const double below = base.y() - p.y(), above = p.y() - (base.y() + height);
  const double axial = std::max({below, above, 0.0});
  return axial == 0.0 ? radial : radial == 0.0 ? axial : std::sqrt(radial * radial + axial * axial);
}

Obstacle Obstacle::Grown(double margin) const {
  Obstacle g = *this;
  if (type == Type::kBox) {
    g.min -= Vec3::Constant(margin);
    g.max += Vec3::Constant(margin);
  } else {
    g.radius += margin;
    g.base.y() -= margin;
    g.height += 2.0 * margin;
  }
  return g;
}

double TrackingMargin::Relieved(double full, const Vec3& p) const {
  double m = full;
  for (const Relief& r : reliefs) m = std::min(m, r.margin_m + slope * (p - r.at).norm());
  return std::max(0.0, m);
}

double TrackingMargin::At(const Vec3& p) const { return Relieved(margin_m, p); }

double TrackingMargin::From(const Vec3& p, int obstacle, double at) const {
  const double more = obstacle >= 0 && static_cast<std::size_t>(obstacle) < more_m.size()
                          ? more_m[static_cast<std::size_t>(obstacle)]
                          : 0.0;
  return more > 0.0 ? Relieved(margin_m + more, p) : at;
}

double TrackingMargin::From(const Vec3& p, int obstacle) const {
  const bool more = obstacle >= 0 && static_cast<std::size_t>(obstacle) < more_m.size() &&
                    more_m[static_cast<std::size_t>(obstacle)] > 0.0;
  return more ? From(p, obstacle, 0.0) : At(p);
}

double TrackingMargin::MostMore() const {
  double most = 0.0;
  for (double m : more_m) most = std::max(most, m);
  return most;
}

bool TetherTouches(const Obstacle& o, const Vec3& p, double margin_m) {
  if (!(margin_m > 0.0)) return o.IntersectsSegment(Vec3::Zero(), p);
  // The pieces' grown solids all lie in the solid grown by the whole margin: a tether clear of
  // that is clear of each (one segment test instead of four, the same answer).
  if (!o.Grown(margin_m).IntersectsSegment(Vec3::Zero(), p)) return false;
  for (int k = 0; k < kTetherPieces; ++k) {
    const double s0 = static_cast<double>(k) / kTetherPieces, s1 = static_cast<double>(k + 1) / kTetherPieces;
    // The grown solid's segment test is cheap and conservative (a box grows at its corners by up to
    // sqrt(3) times the margin); where it says "touches", the exact distance decides, unless its
    // closed-form bound already puts the piece clear (the same answer: the search is not below it).
    const double margin = margin_m * s1;
    if (o.Grown(margin).IntersectsSegment(p * s0, p * s1) &&
        SegmentDistanceBelow(o, p * s0, p * s1) - kBelowSlackM < margin && SegmentDistance(o, p * s0, p * s1) < margin)
      return true;
  }
  return false;
}

bool Obstacle::IntersectsSegment(const Vec3& a, const Vec3& b) const {
  if (type == Type::kBox) return SegmentHitsBox(a, b, min, max);
  // Cylinder: the segment's parameter interval inside the infinite cylinder (a quadratic in the
  // horizontal plane), intersected with the interval between the caps.
  const Vec3 d = b - a;
  double t0 = 0.0, t1 = 1.0;
  if (std::abs(d.y()) < 1e-15) {
    if (a.y() < base.y() || a.y() > base.y() + height) return false;
  } else {
    double ta = (base.y() - a.y()) / d.y(), tb = (base.y() + height - a.y()) / d.y();
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  const double ox = a.x() - base.x(), oz = a.z() - base.z();
  const double qa = d.x() * d.x() + d.z() * d.z();
  const double qb = 2.0 * (ox * d.x() + oz * d.z());
  const double qc = ox * ox + oz * oz - radius * radius;
  if (qa < 1e-30) return qc <= 0.0;  // vertical segment: inside the circle or not
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc < 0.0) return false;
  const double sq = std::sqrt(disc);
  const double r0 = (-qb - sq) / (2.0 * qa), r1 = (-qb + sq) / (2.0 * qa);
  return std::max(t0, r0) <= std::min(t1, r1);
}

std::string Scene::Validate() const {
  std::ostringstream os;
  if (!(std::isfinite(min_length_m) && min_length_m > 0.0))
    os << "tether.min_length = " << min_length_m << " must be finite and > 0";
  else if (!(std::isfinite(max_length_m) && max_length_m > min_length_m))
    os << "tether.max_length = " << max_length_m << " must be finite and > tether.min_length = " << min_length_m;
  else if (!(std::isfinite(singular_cone_half_angle_deg) && singular_cone_half_angle_deg >= 0.0 &&
             singular_cone_half_angle_deg < 90.0))
    os << "singular_cone_half_angle_deg = " << singular_cone_half_angle_deg << " must be within [0, 90)";
  else if (!std::isfinite(min_height_m))
    os << "min_height = " << min_height_m << " must be finite";
  else if (!(std::isfinite(uav_radius_m) && uav_radius_m >= 0.0))
    os << "uav_radius = " << uav_radius_m << " must be finite and >= 0";
  if (os.tellp() != 0) return os.str();
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    const std::string name = "obstacles[" + std::to_string(i) + "]";
    if (o.type == Obstacle::Type::kBox) {
      for (int c = 0; c < 3; ++c)
        if (!(o.min[c] < o.max[c]))
          return name + ".min[" + std::to_string(c) + "] = " + Num(o.min[c]) + " must be < max[" + std::to_string(c) +
                 "] = " + Num(o.max[c]);
    } else {
      if (!(o.radius > 0.0)) return name + ".radius = " + Num(o.radius) + " must be > 0";
      if (!(o.height > 0.0)) return name + ".height = " + Num(o.height) + " must be > 0";
    }
  }
  return {};
}

namespace {

using Json = nlohmann::json;

[[noreturn]] void Bad(const std::string& source, const std::string& what) {
  throw Error(ErrorKind::kMalformedInput, source + ": " + what);
}

double Number(const Json& v, const std::string& source, const std::string& key) {
  if (!v.is_number()) Bad(source, "key \"" + key + "\" must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) Bad(source, "key \"" + key + "\" must be finite");
  return d;
}

Vec3 Point(const Json& v, const std::string& source, const std::string& key) {
  if (!v.is_array() || v.size() != 3) Bad(source, "key \"" + key + "\" must be an array [x, y, z]");
  return {Number(v[0], source, key + "[0]"), Number(v[1], source, key + "[1]"), Number(v[2], source, key + "[2]")};
}

using internal::OnlyKeys;

}  // namespace

std::string SceneToJson(const Scene& scene) {
  Json doc;
  doc["tether"] = {{"min_length", scene.min_length_m}, {"max_length", scene.max_length_m}};
  doc["singular_cone_half_angle_deg"] = scene.singular_cone_half_angle_deg;
  doc["min_height"] = scene.min_height_m;
  doc["uav_radius"] = scene.uav_radius_m;
  Json list = Json::array();
  for (const Obstacle& o : scene.obstacles) {
    if (o.type == Obstacle::Type::kBox)
      list.push_back(
          {{"type", "box"}, {"min", {o.min.x(), o.min.y(), o.min.z()}}, {"max", {o.max.x(), o.max.y(), o.max.z()}}});
    else
      list.push_back({{"type", "cylinder"},
                      {"base", {o.base.x(), o.base.y(), o.base.z()}},
                      {"radius", o.radius},
                      {"height", o.height}});
  }
  doc["obstacles"] = list;
  return doc.dump();
}

namespace {

// The exact distance from [a, b] to the box [lo, hi]: between the parameters where the segment
// crosses one of the box's six planes, each axis is below, inside or above the box throughout, so
// the squared distance there is a quadratic in the parameter, minimised in closed form.
double SegmentBoxDistance(const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi) {
  const Vec3 d = b - a;
  double cuts[8] = {0.0};
  int n = 1;
  for (int c = 0; c < 3; ++c) {
    if (!(std::abs(d[c]) > 1e-300)) continue;
    for (const double plane : {lo[c], hi[c]}) {
      const double t = (plane - a[c]) / d[c];
      if (t > 0.0 && t < 1.0) {  // kept in order as it goes in (at most six)
        int j = n++;
        for (; j > 1 && cuts[j - 1] > t; --j) cuts[j] = cuts[j - 1];
        cuts[j] = t;
      }
    }
  }
  cuts[n++] = 1.0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i + 1 < n; ++i) {
    const double t0 = cuts[i], t1 = cuts[i + 1], mid = 0.5 * (t0 + t1);
    double qa = 0.0, qb = 0.0;  // the piece's squared distance: qa t^2 + qb t + const
    for (int c = 0; c < 3; ++c) {
      const double x = a[c] + d[c] * mid;
      if (x < lo[c] || x > hi[c]) {
        const double e0 = x < lo[c] ? a[c] - lo[c] : a[c] - hi[c];
        qa += d[c] * d[c];
        qb += 2.0 * e0 * d[c];
      }
    }
    const double t = qa > 0.0 ? std::clamp(-qb / (2.0 * qa), t0, t1) : t0;
    const Vec3 p = a + d * t;
    best = std::min(best, (lo - p).cwiseMax(p - hi).cwiseMax(Vec3::Zero()).squaredNorm());
  }
  return std::sqrt(best);
}

}  // namespace

double SegmentDistance(const Obstacle& obstacle, const Vec3& a, const Vec3& b) {
  if (obstacle.IntersectsSegment(a, b)) return 0.0;
  if (obstacle.type == Obstacle::Type::kBox) return SegmentBoxDistance(a, b, obstacle.min, obstacle.max);
  // The distance to a convex set is convex along the segment: a golden-section search to 1e-9 of
  // its length (one distance per step), the least distance it evaluated returned — the distance
  // of a point of the segment, so never below the true one.
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = 0.0, hi = 1.0;
  double m1 = hi - kInvPhi * (hi - lo), m2 = lo + kInvPhi * (hi - lo);
  double f1 = obstacle.Distance(a + (b - a) * m1), f2 = obstacle.Distance(a + (b - a) * m2);
  double least = std::min({f1, f2, obstacle.Distance(a), obstacle.Distance(b)});
  while (hi - lo > 1e-9) {
    if (f1 <= f2) {
      hi = m2;
      m2 = m1;
      f2 = f1;
      m1 = hi - kInvPhi * (hi - lo);
      f1 = obstacle.Distance(a + (b - a) * m1);
      least = std::min(least, f1);
    } else {
      lo = m1;
      m1 = m2;
      f1 = f2;
      m2 = lo + kInvPhi * (hi - lo);
      f2 = obstacle.Distance(a + (b - a) * m2);
      least = std::min(least, f2);
    }
  }
  return least;
}


double SegmentDistanceBelow(const Obstacle& obstacle, const Vec3& a, const Vec3& b) {
  if (obstacle.type == Obstacle::Type::kBox) return SegmentBoxDistance(a, b, obstacle.min, obstacle.max);
  const Vec3 top = obstacle.base + Vec3(0.0, obstacle.height, 0.0);
  const double capsule = model::SegmentSegmentDistance(obstacle.base, top, a, b) - obstacle.radius;
  const double slab = std::max({obstacle.base.y() - std::max(a.y(), b.y()), std::min(a.y(), b.y()) - top.y(), 0.0});
  return std::max({capsule, slab, 0.0});
}

Scene ParseSceneJson(const std::string& text, const std::string& source) {
  const Json doc = internal::ParseJsonDocument<Json>(text, source);
  if (!doc.is_object()) Bad(source, "a scene must be a JSON object");
  OnlyKeys(doc, {"tether", "singular_cone_half_angle_deg", "min_height", "uav_radius", "obstacles"}, source, "");
  Scene scene;
  if (doc.contains("tether")) {
    const Json& t = doc["tether"];
    if (!t.is_object()) Bad(source, "key \"tether\" must be an object");
    OnlyKeys(t, {"min_length", "max_length"}, source, "tether.");
    if (t.contains("min_length")) scene.min_length_m = Number(t["min_length"], source, "tether.min_length");
    if (t.contains("max_length")) scene.max_length_m = Number(t["max_length"], source, "tether.max_length");
  }
  if (doc.contains("singular_cone_half_angle_deg"))
    scene.singular_cone_half_angle_deg =
        Number(doc["singular_cone_half_angle_deg"], source, "singular_cone_half_angle_deg");
  if (doc.contains("min_height")) scene.min_height_m = Number(doc["min_height"], source, "min_height");
  if (doc.contains("uav_radius")) scene.uav_radius_m = Number(doc["uav_radius"], source, "uav_radius");
  if (doc.contains("obstacles")) {
    const Json& list = doc["obstacles"];
    if (!list.is_array()) Bad(source, "key \"obstacles\" must be an array");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Json& o = list[i];
      const std::string key = "obstacles[" + std::to_string(i) + "]";
      if (!o.is_object() || !o.contains("type") || !o["type"].is_string())
        Bad(source, "key \"" + key + ".type\" must be \"box\" or \"cylinder\"");
      Obstacle ob;
      const std::string type = o["type"].get<std::string>();
      if (type == "box") {
        OnlyKeys(o, {"type", "min", "max"}, source, key + ".");
        if (!o.contains("min") || !o.contains("max")) Bad(source, "key \"" + key + "\" needs min and max");
        const Vec3 lo = Point(o["min"], source, key + ".min");
        ob = Obstacle::Box(lo, Point(o["max"], source, key + ".max"));
      } else if (type == "cylinder") {
        OnlyKeys(o, {"type", "base", "radius", "height"}, source, key + ".");
        if (!o.contains("base") || !o.contains("radius") || !o.contains("height"))
          Bad(source, "key \"" + key + "\" needs base, radius and height");
        const Vec3 base = Point(o["base"], source, key + ".base");
        const double radius = Number(o["radius"], source, key + ".radius");
        ob = Obstacle::Cylinder(base, radius, Number(o["height"], source, key + ".height"));
      } else {
        Bad(source, "key \"" + key + ".type\" = \"" + type + "\" must be \"box\" or \"cylinder\"");
      }
      scene.obstacles.push_back(ob);
    }
  }
  const std::string why = scene.Validate();
  if (!why.empty()) Bad(source, why);
  return scene;
}

std::optional<Violation> CheckPoint(const Scene& scene, const Vec3& p, bool check_cone, Report report) {
  const double length = p.norm();
  if (length > scene.max_length_m)
    return MakeViolation(report, Violation::Kind::kMaxLength, [&] {
      return std::string("waypoint needs tether length " + Num(length) + " m > max_length " + Num(scene.max_length_m) +
                         " m");
    });
  if (length < scene.min_length_m)
    return MakeViolation(report, Violation::Kind::kMinLength, [&] {
      return std::string("waypoint needs tether length " + Num(length) + " m < min_length " + Num(scene.min_length_m) +
                         " m");
    });
  if (p.y() < scene.min_height_m)
    return MakeViolation(report, Violation::Kind::kMinHeight, [&] {
      return std::string("waypoint height " + Num(p.y()) + " m < min_height " + Num(scene.min_height_m) + " m");
    });
  if (check_cone && scene.cone().Contains(p)) {
    const double elevation = model::ToTether(p).state.elevation * model::kRadToDeg;
    return MakeViolation(report, Violation::Kind::kSingularCone, [&] {
      return std::string("waypoint elevation " + Num(elevation) + " deg is inside the singular cone (> " +
                         Num(90.0 - scene.singular_cone_half_angle_deg) + " deg)");
    });
  }
  const double margin = scene.tracking.active() ? scene.tracking.At(p) : 0.0;
  // Near the cone the position primitive's polar loops swing the UAV round the reel: the tracking
  // margin keeps a planned point that far outside the cone too.
  if (check_cone && margin > 0.0) {
    const double outside = scene.cone().SignedDistance(p);
    if (outside < margin)
      return Violation{
          Violation::Kind::kSingularCone,
          "waypoint is " + Num(outside) + " m from the singular cone < tracking margin " + Num(margin) + " m"};
  }
  // The ground is an obstacle like the others for the UAV's sphere once there is a margin to keep
  // (min_height, checked above, is the scene's own limit).
  if (margin > 0.0 && p.y() - scene.tracking.ground_y_m - scene.uav_radius_m < margin)
    return MakeViolation(report, Violation::Kind::kMinHeight, [&] {
      return std::string("waypoint is " + Num(p.y() - scene.tracking.ground_y_m) + " m above the ground < uav_radius " +
                         Num(scene.uav_radius_m) + " m + tracking margin " + Num(margin) + " m");
    });
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    const double clearance = o.Distance(p);
    const double from = margin > 0.0 ? scene.tracking.From(p, static_cast<int>(i), margin) : 0.0;
    if (clearance < scene.uav_radius_m + from)
      return MakeViolation(report, Violation::Kind::kObstacle, [&] {
        return std::string("waypoint is " + Num(clearance) + " m from obstacles[" + std::to_string(i) +
                           "] < uav_radius " + Num(scene.uav_radius_m) + " m" +
                           (from > 0.0 ? " + tracking margin " + Num(from) + " m" : std::string()));
      });
    if (TetherTouches(o, p, scene.tracking.TetherExempt(static_cast<int>(i)) ? 0.0 : from))
      return MakeViolation(report, Violation::Kind::kTether, [&] {
        return std::string("the tether to the waypoint passes through obstacles[" + std::to_string(i) + "]" +
                           (from > 0.0 ? " grown by its tracking margin " + Num(from) + " m" : std::string()));
      });
  }
  return std::nullopt;
}

}  // namespace tetherplan::planner
