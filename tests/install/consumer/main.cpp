#include <tetherplan/tetherplan.hpp>

#include <cstdio>

int main() {
  namespace tp = tetherplan;
  tp::planner::PlanRequest request;
  request.path = {{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}};
  request.spacing = tp::planner::ParseSpacingSpec("uniform:1");
  request.planning = tp::planner::PlanningMode::kOff;
  const tp::planner::Plan plan = tp::planner::MakePlan(request).plan;
  tp::control::FlightOptions options;
  const tp::control::FlightRecord r = tp::control::Fly(plan.waypoints, tp::model::PlantParams{}, options, 1);
  std::printf("%zu waypoints, %s\n", plan.waypoints.size(), tp::control::ToString(r.status));
  return r.completed() ? 0 : 1;
}
