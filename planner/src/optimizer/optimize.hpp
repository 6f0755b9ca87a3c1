// The optimiser's entry point inside the planner (MakePlan calls it for --spacing optimized).
#pragma once

#include "tetherplan/planner/planner.hpp"

namespace tetherplan::planner::internal {

struct OptimizedPlan {
  control::WaypointList waypoints;
  std::string selected;          // "optimized" or "uniform:H"
  std::vector<LegRecord> legs;   // when the optimised plan was kept
  Prediction predicted;
  SolverSummary solver;
  OptimizerSummary summary;
  std::vector<ParetoPoint> pareto;
};

// Calibrates, optimises and verifies the waypoints along `reference` (docs/optimizer.md).
OptimizedPlan OptimizeReference(const model::Polyline& reference, const PlanRequest& request);

}  // namespace tetherplan::planner::internal
