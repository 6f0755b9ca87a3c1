// The density optimiser behind `--spacing optimized` (the contract's default).
//
//   1. Calibrate: fly the reference's legs in the simulated plant over a band of plants, each
//      flight giving every leg a random count, speed, radius and primitive, and fit the prediction
//      model (prediction_model.hpp) by least squares on what the legs measured.
//   2. Optimise: Ipopt minimises the model's J over every leg's (count, speed, radius, primitive)
//      with exact first and second derivatives, from the best point of a coarse grid; the counts
//      and primitives are rounded and the rounding repaired leg by leg on the model.
//   3. Verify, do not trust: the optimised plan and the uniform plans the model ranks highest are
//      flown over the band with common random numbers, and the best measured one is kept.
//
// On any Ipopt failure the verified best uniform plan is kept and the summary says why.
// docs/optimizer.md has the design and the measurements.
#pragma once

#include <string>
#include <vector>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/plant_aware_model.hpp"
#include "tetherplan/planner/prediction_model.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

struct OptimizerOptions {
  LegBounds bounds;
  model::PlantBandOptions band;  // the plants calibrated and verified over (band.seed: the plan's)
  // Calibration: about this many leg observations per primitive, in flights of the whole path.
  int calibration_observations = 48;
  int min_calibration_flights = 4;
  int max_calibration_flights = 48;
  // Verification: trials per candidate, fewer for long paths so that a candidate's flights stay
  // within verification_budget_s of simulated time (never fewer than min_verification_trials).
  int verification_trials = 12;
  int min_verification_trials = 4;
  double verification_budget_s = 720.0;
  // The uniform densities (of the paper's five), ranked by the model, verified beside it; for the
  // composite each both as `uniform:H` (velocity legs) and `uniform:H/position`.
  int uniform_alternatives = 5;
  // Local search in flight: after the first round, the leader's neighbours in speed, radius and
  // density (as the optimised plan's) fly the first round's trials, and the search steps to the
  // best of them where its paired difference beats the leader by more than
  // search_step_standard_errors standard errors; then round that one, at most search_rounds
  // rounds (0: no search).  Where the flights beat the model's plan, they search round what beat it.
  int search_rounds = 2;
  double search_step_standard_errors = 1.0;
  // The best few after the first round fly twice as many trials again before the choice: five
  // since the search (three before), so that a lucky first round among the more candidates
  // displaces no better plan from them.  A long path, whose first round the budget cut below
  // verification_trials, keeps long_path_finalists: its flights are what its plan costs (a
  // 100-corner path: 4 trials of about 800 simulated seconds each).
  int finalists = 5;
  int long_path_finalists = 3;
  // The prediction: the plant-aware model calibrated offline (plant_aware_model.hpp) when the
  // plan's band of plants lies inside its trained band; else (or with use_shipped_model false)
  // calibrated on this plan's own flights.  `model` overrides the shipped one (the caller's,
  // outliving the call).
  bool use_shipped_model = true;
  const PlantAwareModel* model = nullptr;
  double max_cpu_time_s = 1.0;   // Ipopt's limit
  int max_iterations = 200;      // Ipopt's limit

  std::string Validate() const;
};

// One plan the verification flew.
struct VerifiedCandidate {
  // "optimized", one of its neighbours in speed, radius and density ("optimized:slower",
  // "optimized:faster", "optimized:tighter", "optimized:wider", "optimized:sparser",
  // "optimized:denser") or "uniform:H" ("uniform:H/position").
  std::string name;
  // Candidates that fly exactly these waypoints, and so were not flown again.
  std::vector<std::string> same_as;
  int waypoints = 0;
  double model_objective = 0.0;  // what the prediction model expected
  double objective = 0.0, cross_track_error_m = 0.0, angular_difference_deg = 0.0;  // measured means
  double completion_rate = 0.0;
  // Over the band: the worst and best plant's mean J and the worst plant's completion.
  double objective_min = 0.0, objective_max = 0.0, completion_min = 0.0;
  int trials = 0;
};

// What the optimiser did, in the style of Ceres' Solver::Summary.
struct OptimizerSummary {
  int legs = 0;
  // "plant-aware model (shipped, kinematic)", or "calibrated on this plan's flights"; and why a
  // shipped model was not used, when there is one.
  std::string model_source, model_note;
  int calibration_flights = 0, calibration_observations = 0;
  PredictionModel model;
  std::string ipopt_status = "not_run";
  int ipopt_iterations = 0;
  double relaxed_objective = 0.0;  // model J at Ipopt's continuous solution
  double rounded_objective = 0.0;  // model J after rounding the counts and primitives
  std::vector<VerifiedCandidate> candidates;
  int chosen = -1;  // index into candidates
  // The chosen plan against the runner-up on their common flights (Prediction::paired_*).
  int runner_up = -1;
  double paired_difference = 0.0, paired_standard_error = 0.0;
  int paired_trials = 0;
  bool fell_back = false;
  std::string message;
  // Wall-clock seconds: for --verbose on stderr, never written into a plan (plans are byte-stable).
  double calibration_time_s = 0.0, solve_time_s = 0.0, verification_time_s = 0.0;

  // A few lines: calibration, solve, verification and the choice.
  std::string BriefReport() const;
};

// One point of the Pareto front over the smoothness weight.
struct ParetoPoint {
  double smoothness_weight_m_per_deg = 0.0;
  int waypoints = 0;
  double model_cross_track_error_m = 0.0, model_angular_difference_deg = 0.0;
  double cross_track_error_m = 0.0, angular_difference_deg = 0.0, completion_rate = 0.0;  // flown
};

// The optimiser's stage of MakePlan on its own: the waypoints along a reference that the stage
// before it (reference.hpp) made valid in the scene.
struct OptimizerRequest {
  model::Polyline reference;
  Scene scene;  // the verification's flights are judged against it
  control::ControllerKind controller = control::ControllerKind::kComposite;
  // The plant to plan for; calibration and verification fly over a band around it (options.band).
  model::PlantParams plant;
  control::FlightOptions flight;
  OptimizerOptions options;
  double smoothness_weight_m_per_deg = 0.01;
  double speed_mps = 0.3;            // the uniform candidates' speed
  double acceptance_radius_m = 0.4;  // and radius
  std::uint64_t seed = 0;
  std::vector<double> pareto_weights;  // also solve and fly the plan at each of these weights
};

// Step 1 alone: the reference's legs, the band of plants, the flight options it flies them with,
// and the fitted prediction model.  Throws Error(kUsage) on invalid options.
struct Calibration {
  std::vector<LegGeometry> legs;
  std::vector<model::PlantParams> band;
  control::FlightOptions flight;
  PredictionModel model;
  std::vector<LegObservation> leg_observations;  // what the model was fitted on
  int flights = 0, observations = 0;
  // Set when the plant-aware model predicts (no flights were flown; `model` is empty).
  const PlantAwareModel* plant_aware = nullptr;
  std::string model_source, model_note;
};
Calibration CalibratePrediction(const OptimizerRequest& request);

// Steps 1-3: calibrated, optimised and verified waypoints along the reference.
struct OptimizedPlan {
  control::WaypointList waypoints;
  std::string selected;         // a VerifiedCandidate name: "optimized", "optimized:slower", "uniform:H" ...
  std::vector<LegRecord> legs;  // when the optimised plan was kept
  Prediction predicted;
  SolverSummary solver;
  OptimizerSummary summary;
  std::vector<ParetoPoint> pareto;
};
OptimizedPlan OptimizeReference(const OptimizerRequest& request);

}  // namespace tetherplan::planner
