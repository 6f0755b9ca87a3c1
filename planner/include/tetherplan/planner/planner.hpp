// From a Cartesian path to a plan: merge near-duplicate corners and check their limits in the
// scene, then three stages, each callable alone:
//   1. the reference (reference.hpp): each leg kept or detoured round the cone and the obstacles;
//   2. the waypoints on it (SpaceReference): uniform spacing and the paper's modes, predicted by
//      simulating them, or the optimiser (optimizer.hpp, with its own OptimizerRequest);
//   3. the safety verification (VerifySafety): the plan flown over a band of plants, re-planned
//      through 1 and 2 with larger tracking margins where its flights came close (safety_verification.hpp).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/planner/contact_plan.hpp"
#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/optimizer.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/reference.hpp"
#include "tetherplan/planner/safety_verification.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

struct PlanRequest {
  model::Polyline path;         // the input corners, reel frame
  std::string source = "path";  // for messages
  Scene scene;
  control::ControllerKind controller = control::ControllerKind::kComposite;
  SpacingSpec spacing;
  PlanningMode planning = PlanningMode::kAuto;
  // allow: corners the straight tether cannot reach get a chain of contacts (PlanWithContacts), and
  // so does a path no straight plan flies when the contact graph reaches a corner of it wrapped.
  TetherContactMode tether_contact = TetherContactMode::kForbid;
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
  // Every plan is flown before it is written (safety_verification.hpp): tracking margins, verification flights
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

// Stage 2: the waypoints on a reference, the optimiser's choice (--spacing optimized) or uniform
// spacing with the paper's modes and a prediction from request.prediction_trials flights.  Its
// warnings are the optimiser's fallback, if any.
PlanResult SpaceReference(const PlanRequest& request, const Reference& reference);

// Stage 3: `result`, the waypoints on `ref`, flown request.safety.trials times over the band; if a
// leg fails, re-planned (BuildReference with larger margins, then SpaceReference) until a plan
// passes or request.safety.max_rounds plans have been tried.  The result's warnings: the used
// reference's, the spacing's, then the verification's.  Throws Error(kNoPlan) when none passes.
PlanResult VerifySafety(const PlanRequest& request, const ReferenceRequest& reference, Reference ref,
                        PlanResult result);

// The safety flights' plants: the optimiser's band (seeded by the request) and its slow, disturbed
// corner (model::StressedCorner) — the plants a plan meets are often off in every field at once,
// which the band's Latin hypercube almost never draws.
std::vector<model::PlantParams> SafetyBand(const PlanRequest& request);

// MakePlan's route when `--tether-contact allow` and a corner's straight tether is blocked, or
// the straight plan was refused and the contact graph reaches a corner wrapped (contact_plan.hpp): the contact
// reference, uniform waypoints on it (the optimiser does not model contacts yet: optimized spacing is flown
// uniform:0.5, with a warning), the prediction, and the verification flights over SafetyBand, every one judged with the
// wrapped tether; a plan any of them collided in is refused (Error(kNoPlan)).  In either plant model (request.plant's:
// the verification flies its band).  `corners` merged and checked as MakePlan checks them, but for their tethers.
PlanResult PlanWithContacts(const PlanRequest& request, const model::Polyline& corners);

// The optimiser's request for a reference, as MakePlan makes it from a plan request.
OptimizerRequest OptimizerRequestOf(const PlanRequest& request, const model::Polyline& reference);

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
