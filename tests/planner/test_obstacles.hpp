// Test helper: a box obstacle by its corners.
#pragma once

#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner::test_scenes {

inline Obstacle Box(const Vec3& lo, const Vec3& hi) {
  Obstacle o;
  o.type = Obstacle::Type::kBox;
  o.min = lo;
  o.max = hi;
  return o;
}

}  // namespace tetherplan::planner::test_scenes
