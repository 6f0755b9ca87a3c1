#include <tetherplan/tetherplan.hpp>

#include <cmath>
#include <cstdio>

// A mission planner's use of the installed package: one call, a request in, an optimised plan with
// its prediction out (Ipopt and NLopt re-found by tetherplanConfig.cmake), a flight of it, and its
// export for QGroundControl (GeographicLib).
int main() {
  namespace tp = tetherplan;
  tp::planner::PlanRequest request;
  request.path = {{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}};
  request.planning = tp::planner::PlanningMode::kOff;  // --spacing optimized is the default
  const tp::planner::PlanResult result = tp::planner::MakePlan(request);
  const tp::planner::Plan& plan = result.plan;
  tp::control::FlightOptions options;
  const tp::control::FlightRecord r = tp::control::Fly(plan.waypoints, tp::model::PlantParams{}, options, 1);
  tp::mission::ExportOptions site;
  site.site = {47.397742, 8.545594, 488.0, 0.0};
  const tp::mission::Mission mission =
      tp::mission::ReadQgcPlan(tp::mission::ExportPlan(plan, site, tp::mission::ExportFormat::kQgc), "mission.plan");
  // The shipped prediction models come with the library (no data directory needed).
  const bool models = !tp::planner::ShippedModel(tp::model::PlantModel::kKinematic).empty() &&
                      !tp::planner::ShippedModel(tp::model::PlantModel::kDynamic).empty();
  std::printf("%zu waypoints (%s, Ipopt %s, %s), predicted J %.3f, %s, %zu exported\n", plan.waypoints.size(),
              plan.selected.c_str(), plan.solver.status.c_str(), result.optimizer.model_source.c_str(),
              plan.predicted.objective, tp::control::ToString(r.status), mission.waypoints.size());
  return r.completed() && plan.solver.status == "Solve_Succeeded" && std::isfinite(plan.predicted.objective) &&
                 models && mission.waypoints.size() == plan.waypoints.size()
             ? 0
             : 1;
}
