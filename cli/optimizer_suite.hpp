// `bench --suite optimizer`: the missions and plants the optimised plan is proven on, embedded so
// that the suite needs no data files.  The optimiser never sees the plant a mission is judged in:
// it plans for the default plant (and its band); the fifteen uniform plans are chosen in hindsight
// in the judging plant itself, on seeds kept apart from the evaluation.
#pragma once

#include <string>
#include <vector>

#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::cli {

struct SuiteMission {
  std::string name;
  std::string description;
  model::Polyline corners;
  planner::Scene scene;
  planner::PlanningMode planning = planner::PlanningMode::kAuto;
};

struct SuitePlant {
  std::string name;
  std::string description;
  model::PlantParams params;
};

// The paper's two paths (path 2 flown over the reel, as the paper flew it) and six of ours.
const std::vector<SuiteMission>& OptimizerMissions();
// The default plant and three plants off it by up to 30 % per field.
// The judging plants, derived from `nominal` (the first is `nominal` itself).
std::vector<SuitePlant> OptimizerPlants(const model::PlantParams& nominal = model::PlantParams{});

}  // namespace tetherplan::cli
