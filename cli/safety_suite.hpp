// `bench --suite safety`: the obstacle scenes every plan must fly without touching anything, and
// the plants it is judged in.  Embedded, so that the suite needs no data files; the tests fly the
// same scenes (tests/cli/safety_suite_test.cpp).
#pragma once

#include <vector>

#include "optimizer_suite.hpp"

namespace tetherplan::cli {

// Issue 9's box across the path, a low box that only the tether can touch, a pillar, and a slot
// between two boxes narrower than the tracking error (0.6 m for a 0.4 m UAV).
const std::vector<SuiteMission>& SafetyMissions();

// The judging plants: the default, the optimiser suite's three plants off it, and eight plants
// drawn within +-30 % per field (model::PlantBand) on a seed of their own, apart from the band the
// planner verified over.
std::vector<SuitePlant> SafetyPlants(const model::PlantParams& nominal = model::PlantParams{});

}  // namespace tetherplan::cli
