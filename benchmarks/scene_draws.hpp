// The cluttered scenes and random goals the issue-22 benchmarks share (tetherplan_reachability,
// tetherplan_contact_flights): a start in front of the reel, scenes of boxes and pillars drawn
// round it (held out of the tests), and goals the UAV itself may occupy.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/scene.hpp"

namespace scene_draws {

namespace tp = tetherplan;
using tp::model::Vec3;

inline const Vec3 kStart(0.0, 1.5, 1.0);  // in front of the reel, 1.5 m up: every scene here keeps it clear

// A scene held out of the tests: boxes and pillars drawn round the reel on `seed`, none within
// 0.8 m of the start nor of the reel's axis (13 obstacles, 8 of them boxes, unless told).
inline tp::planner::Scene GeneratedScene(std::uint64_t seed, double max_length_m, int obstacles = 13) {
  const int boxes = obstacles * 8 / 13;
  tp::planner::Scene scene;
  scene.max_length_m = max_length_m;
  tp::model::Rng rng(seed);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); };
  while (static_cast<int>(scene.obstacles.size()) < obstacles) {
    const bool pillar = static_cast<int>(scene.obstacles.size()) >= boxes;
    const double r = uniform(1.0, 4.0), a = uniform(-M_PI, M_PI);
    const Vec3 centre(r * std::sin(a), 0.0, r * std::cos(a));
    const double height = uniform(0.5, 3.0);
    tp::planner::Obstacle o;
    if (pillar) {
      o = tp::planner::Obstacle::Cylinder(centre, uniform(0.15, 0.4), height);
    } else {
      const double hx = uniform(0.15, 0.6), hz = uniform(0.15, 0.6);
      o = tp::planner::Obstacle::Box(centre - Vec3(hx, 0.0, hz), centre + Vec3(hx, height, hz));
    }
    if (o.Distance(kStart) < 0.8 || o.Distance(Vec3(0.0, 0.5, 0.0)) < 0.8 || o.Distance(Vec3(0.0, 2.0, 0.0)) < 0.8)
      continue;
    scene.obstacles.push_back(o);
  }
  return scene;
}

// A goal the UAV itself may occupy: inside the tether's length, above the height limit by its
// radius, clear of every obstacle by its radius, outside the singular cone above the reel.
inline bool UavMayBeAt(const tp::planner::Scene& scene, const Vec3& p) {
  const double length = p.norm();
  if (length < scene.min_length_m || length > scene.max_length_m) return false;
  if (p.y() < scene.min_height_m + scene.uav_radius_m) return false;
  if (scene.cone().Contains(p)) return false;
  for (const auto& o : scene.obstacles)
    if (o.Distance(p) < scene.uav_radius_m) return false;
  return true;
}

inline std::vector<Vec3> DrawGoals(const tp::planner::Scene& scene, int n, std::uint64_t seed) {
  tp::model::Rng rng(seed);
  std::vector<Vec3> goals;
  const double r = scene.max_length_m;
  while (static_cast<int>(goals.size()) < n) {
    const Vec3 p(r * (2.0 * rng.Uniform01() - 1.0), r * rng.Uniform01(), r * (2.0 * rng.Uniform01() - 1.0));
    if (UavMayBeAt(scene, p)) goals.push_back(p);
  }
  return goals;
}

}  // namespace scene_draws
