// From a Cartesian path to a plan: merge near-duplicate corners, check the waypoints' limits in
// the scene, keep or detour each leg, space the waypoints, assign each leg its primitive, and
// predict the flight by simulating it.
#pragma once

#include <string>
#include <vector>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

enum class PlanningMode {
  kAuto,  // keep valid legs, replace invalid ones by an OMPL detour
  kOff,   // the input as it is; only the waypoints' own limits are checked
};
const char* ToString(PlanningMode m);

struct PlanRequest {
  model::Polyline path;         // the input corners, reel frame
  std::string source = "path";  // for messages
  Scene scene;
  control::ControllerKind controller = control::ControllerKind::kComposite;
  SpacingSpec spacing;
  PlanningMode planning = PlanningMode::kAuto;
  DetourOptions detour;
  double smoothness_weight_m_per_deg = 0.01;
  std::uint64_t seed = 0;
  double acceptance_radius_m = 0.4;
  double speed_mps = 0.3;
  // The prediction flies the plan this many times in the default plant.
  int prediction_trials = 3;
  model::PlantParams plant;
  control::FlightOptions flight;

  std::string Validate() const;
};

struct PlanResult {
  Plan plan;
  std::vector<std::string> warnings;  // for stderr
};

// Throws tetherplan::Error: kUsage for options that cannot be honoured, kInfeasible for a waypoint
// that breaks a limit, kNoPlan when a needed detour cannot be found.
PlanResult MakePlan(const PlanRequest& request);

// The primitive of each leg for a controller: for the composite, position control for legs
// that come within the composite guard's elevation of the cone, velocity control elsewhere.
void AssignModes(control::ControllerKind controller, const control::SingularityGuard& guard,
                 control::WaypointList& waypoints);

// Flies the plan `trials` times and averages the contract's metrics.
Prediction Predict(const Plan& plan, const model::PlantParams& plant, const control::FlightOptions& flight, int trials,
                   std::uint64_t seed);

}  // namespace tetherplan::planner
