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

  // Distance from p to the solid (0 inside).
  double Distance(const Vec3& p) const;
  // True if the closed segment [a, b] touches the solid.
  bool IntersectsSegment(const Vec3& a, const Vec3& b) const;
};

struct Scene {
  double min_length_m = 0.5;
  double max_length_m = 45.0;  // the tethered-flight ceiling the paper cites
  double singular_cone_half_angle_deg = 10.0;
  double min_height_m = 0.3;
  double uav_radius_m = 0.25;
  std::vector<Obstacle> obstacles;

  std::string Validate() const;
  model::SingularCone cone() const { return model::SingularCone{singular_cone_half_angle_deg * model::kDegToRad}; }
};

// Parses the scene JSON (every key optional; unknown keys, wrong types and impossible values
// are errors naming the key).  Throws Error(kMalformedInput).
Scene ParseSceneJson(const std::string& text, const std::string& source);
// The scene as the contract's JSON, every key written (byte-stable; ParseSceneJson reads it back).
std::string SceneToJson(const Scene& scene);

// The distance from the closed segment [a, b] to the solid (0 if they touch): exact for these
// convex solids, whose distance is convex along a line (a ternary search on the parameter).
double SegmentDistance(const Obstacle& obstacle, const Vec3& a, const Vec3& b);

// Which of a point's limits fail.  `check_cone` false skips the singular cone (the waypoints'
// own limits, as `--planning off` checks them).
struct Violation {
  enum class Kind { kMinLength, kMaxLength, kSingularCone, kMinHeight, kObstacle, kTether } kind;
  std::string message;  // e.g. "waypoint needs tether length 52.3 m > max_length 45 m"
};
std::optional<Violation> CheckPoint(const Scene& scene, const Vec3& p, bool check_cone = true);

}  // namespace tetherplan::planner
