// The contract's scene: tether limits, the singular cone, the floor, the UAV's radius and
// obstacles, and the validity of a point (UAV and tether) in it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tetherplan/model/kinematics.hpp"

namespace tetherplan::planner {

using model::Vec3;

struct Obstacle {
  enum class Type { kBox, kCylinder } type = Type::kBox;
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();  // box corners
  Vec3 base = Vec3::Zero();                     // cylinder: centre of the bottom face
  double radius = 0.0, height = 0.0;            // cylinder (vertical, along +y)

  // An axis-aligned box by its corners (min <= max on each axis).
  static Obstacle Box(const Vec3& min, const Vec3& max);
  // A vertical cylinder (along +y) by the centre of its bottom face, its radius and height.
  static Obstacle Cylinder(const Vec3& base, double radius, double height);

  // Distance from p to the solid (0 inside).
  double Distance(const Vec3& p) const;
  // The solid grown by `margin` in every direction (a box on every side, a cylinder in radius and
  // at both ends): a superset of its Minkowski sum with a ball of that radius.
  Obstacle Grown(double margin) const;
  // True if the closed segment [a, b] touches the solid.
  bool IntersectsSegment(const Vec3& a, const Vec3& b) const;
};

// Planning only, never read from or written to a scene file: the tracking margin by which the
// planner keeps the UAV and its tether further from every obstacle than uav_radius (safety_verification.hpp).
// At a point p it is margin_m, reduced near each relief point r to r.margin_m + slope * |p - r.at|
// (a leg's own ends, which must stay valid).  The tether to p is kept At(p) * s from an obstacle at the
// fraction s of its length from the reel, as a deviation of the UAV moves a straight tether.
struct TrackingMargin {
  struct Relief {
    Vec3 at = Vec3::Zero();
    double margin_m = 0.0;
  };
  double margin_m = 0.0;
  std::vector<Relief> reliefs;
  double slope = 0.5;  // per metre from a relief point: gentle enough for a tether to follow
  // Contact plans (SceneAbout): the obstacle whose edge holds the virtual reel.  The tether leaves
  // that edge 1 cm outside it, so no margin is asked of the tether from it (the UAV keeps it).
  int reel_holder = -1;
  bool TetherExempt(int obstacle) const { return obstacle >= 0 && obstacle == reel_holder; }
  // The ground's height in this scene's frame, for the margin kept from it (SceneAbout: below the
  // virtual reel; 0, the reel's own plane, otherwise).
  double ground_y_m = 0.0;
  // Contact plans: more kept from some obstacles (indexed as the scene's; empty or 0: none), by the
  // UAV's sphere and by the tether, relieved near the relief points as margin_m is: the obstacles
  // a way's verification flights touched (ContactReferenceOptions::keep_more_m).
  std::vector<double> more_m;

  bool active() const { return margin_m > 0.0; }
  double At(const Vec3& p) const;
  // The margin kept from obstacle `obstacle` at p: At(p), with that obstacle's more_m added to
  // margin_m before the reliefs cap it.
  double From(const Vec3& p, int obstacle) const;
  // The same, given at = At(p) (returned as it is where the obstacle is asked for no more).
  double From(const Vec3& p, int obstacle, double at) const;
  // The largest of more_m (0 when empty).
  double MostMore() const;

 private:
  // `full`, capped near each relief point as margin_m is, and never below 0.
  double Relieved(double full, const Vec3& p) const;
};

struct Scene {
  double min_length_m = 0.5;
  double max_length_m = 45.0;  // the tethered-flight ceiling the paper cites
  double singular_cone_half_angle_deg = 10.0;
  double min_height_m = 0.3;
  double uav_radius_m = 0.25;
  std::vector<Obstacle> obstacles;
  TrackingMargin tracking;  // planning only (above)

  std::string Validate() const;
  model::SingularCone cone() const { return model::SingularCone{singular_cone_half_angle_deg * model::kDegToRad}; }
};

// Parses the scene JSON (every key optional; unknown keys, wrong types and impossible values
// are errors naming the key).  Throws Error(kMalformedInput).
Scene ParseSceneJson(const std::string& text, const std::string& source);
// The scene as the contract's JSON, every key written (byte-stable; ParseSceneJson reads it back).
std::string SceneToJson(const Scene& scene);

// The distance from the closed segment [a, b] to the solid (0 if they touch), the distance of a
// point of the segment (never below the true one): for a box exact in closed form (the squared
// distance is a quadratic between the parameters where the segment crosses the box's planes), for
// a cylinder to 1e-9 of the segment's length (the distance to a convex solid is convex along a
// line: a golden-section search on the parameter).
double SegmentDistance(const Obstacle& obstacle, const Vec3& a, const Vec3& b);
// The same bounded from below in closed form, for the callers that only need to know that a
// segment is clearly farther than some threshold: for a box SegmentDistance's own, for a cylinder
// (about a tenth of the search's cost) the larger of the distances to two solids that contain it,
// its capsule (the axis grown by the radius) and its slab between the caps.  Never above
// SegmentDistance by more than rounding (kBelowSlackM covers it).
double SegmentDistanceBelow(const Obstacle& obstacle, const Vec3& a, const Vec3& b);
inline constexpr double kBelowSlackM = 1e-9;

// Which of a point's limits fail.  `check_cone` false skips the singular cone (the waypoints'
// own limits, as `--planning off` checks them).
struct Violation {
  enum class Kind { kMinLength, kMaxLength, kSingularCone, kMinHeight, kObstacle, kTether } kind;
  std::string message;  // e.g. "waypoint needs tether length 52.3 m > max_length 45 m"
};
// Whether a check words the violation it finds: the planners' validity checkers ask millions of
// times and read only the verdict (formatting the numbers was a seventh of a contact plan's time).
enum class Report { kWithMessage, kVerdictOnly };
template <class Message>
Violation MakeViolation(Report report, Violation::Kind kind, Message&& message) {
  return Violation{kind, report == Report::kWithMessage ? message() : std::string()};
}
std::optional<Violation> CheckPoint(const Scene& scene, const Vec3& p, bool check_cone = true,
                                    Report report = Report::kWithMessage);

// Whether the straight tether from the reel to p touches `obstacle` grown by margin_m * s at the
// fraction s of its length (checked on kTetherPieces pieces, each against its outer end's growth:
// conservative).  margin_m = 0: the plain segment test.
inline constexpr int kTetherPieces = 4;
bool TetherTouches(const Obstacle& obstacle, const Vec3& p, double margin_m);

}  // namespace tetherplan::planner
