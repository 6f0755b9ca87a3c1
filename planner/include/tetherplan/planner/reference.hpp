// The first stage of MakePlan: the reference the waypoints are spaced along.  Each straight leg of
// the input is kept if it is valid in the scene grown by its tracking margin, else replaced by an
// OMPL detour planned in that grown scene (detour.hpp); the whole reference is re-checked every
// 1 cm in the real scene.  The safety stage (safety_verification.hpp) calls it again with larger margins where
// flights came close.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tetherplan/model/polyline.hpp"
#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

struct ReferenceRequest {
  model::Polyline corners;      // the input, near-duplicates merged, every corner within its limits
  std::string source = "path";  // for messages
  Scene scene;
  bool planning = true;  // false (--planning off): the input as it is, no margins, no detours
  DetourOptions detour;
  std::uint64_t seed = 0;  // each leg's detour attempts are seeded from it, the leg and the attempt
};

struct Reference {
  model::Polyline points;
  std::vector<int> leg_of_segment;  // the input leg (0-based) of each segment of `points`
  std::vector<double> margins;      // per input leg: the margin it was planned with
  std::vector<DetourRecord> detours;
  std::vector<std::string> warnings;
};

// The reference for one set of per-leg margins (one per input leg).  A margin that leaves no
// detour within the time limit is brought halfway down to its floor (`floors`, per leg; none: 0),
// twice, then to the floor, then dropped (`margins` of the result says what each leg was planned
// with).  The safety stage's floors are the margins the plan it grows was made with: a larger
// margin that leaves no detour must not fall below what was already flown and found too small.
// Throws Error(kNoPlan) when a leg has no detour, or when a detour or the reference fails the
// dense re-check.
Reference BuildReference(const ReferenceRequest& request, const std::vector<double>& margins,
                         const std::vector<double>& floors = {});

}  // namespace tetherplan::planner
