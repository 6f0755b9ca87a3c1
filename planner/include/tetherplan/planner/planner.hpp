// From a Cartesian path to a plan: merge near-duplicate corners, check the waypoints' limits in
// the scene, keep or detour each leg, space the waypoints, assign each leg its primitive, and
// predict the flight by simulating it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/optimizer.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/safety.hpp"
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
  // Uniform spacing: the prediction flies the plan this many times in `plant`.
  int prediction_trials = 3;
  // The plant to plan for (`plan --plant`); optimized spacing calibrates and verifies over a band
  // of plants around it (optimizer.band).
  model::PlantParams plant;
  control::FlightOptions flight;
  OptimizerOptions optimizer;
  // Optimized spacing: also solve and fly the plan at each of these weights (`--pareto`).
  std::vector<double> pareto_weights;
  // Every plan is flown before it is written (safety.hpp): tracking margins, verification flights
  // over optimizer.band, re-planning.
  SafetyOptions safety;
  // If set, told one line per safety round (plan --verbose prints them on stderr).
  std::function<void(const std::string&)> log;

  std::string Validate() const;
};

struct PlanResult {
  Plan plan;
  std::vector<std::string> warnings;  // for stderr
  OptimizerSummary optimizer;         // optimized spacing: what the optimiser did (plan --verbose)
  std::vector<ParetoPoint> pareto;    // for request.pareto_weights
};

// The smoothness weight's limits: J = CTE + w * angle must stay a trade-off (w > 0), and above
// 1 m/deg a degree of angle would outweigh a metre of error.
inline constexpr double kMaxSmoothnessWeightMPerDeg = 1.0;

// Throws tetherplan::Error: kUsage for options that cannot be honoured, kInfeasible for a waypoint
// that breaks a limit, kNoPlan when a needed detour cannot be found or no plan passes its safety
// verification (a flight touched an obstacle) within safety.max_rounds plans.
PlanResult MakePlan(const PlanRequest& request);

// The primitive of each leg for a controller: for the composite, position control for legs
// that come within the composite guard's elevation of the cone, velocity control elsewhere.
void AssignModes(control::ControllerKind controller, const control::SingularityGuard& guard,
                 control::WaypointList& waypoints);

// The optimiser's calibration on its own (optimizer.hpp, step 1): the reference's legs, the band
// of plants, the flight options it flies them with, and the fitted prediction model.
struct Calibration {
  std::vector<LegGeometry> legs;
  std::vector<model::PlantParams> band;
  control::FlightOptions flight;
  PredictionModel model;
  std::vector<LegObservation> leg_observations;  // what the model was fitted on
  int flights = 0, observations = 0;
};
Calibration CalibratePrediction(const model::Polyline& reference, const PlanRequest& request);

// A plan read from a file is input too: every waypoint must be within the scene's limits (tether
// length, min_height, obstacles, the straight tether to it; not the cone, which `--planning off`
// flies through) and within the plant's tether length.  Throws Error(kInfeasible) naming the
// waypoint, the value and the limit: `simulate` exits 3 instead of flying into a stop until stuck.
void CheckPlanWithinLimits(const Plan& plan, const Scene& scene, const model::PlantParams& plant,
                           const std::string& source);

// Flies the plan `trials` times in `plant` (the executor told it; trial t on DeriveSeed(seed, 1000 + t))
// and averages the contract's metrics.
Prediction Predict(const Plan& plan, const model::PlantParams& plant, const control::FlightOptions& flight, int trials,
                   std::uint64_t seed);

}  // namespace tetherplan::planner
