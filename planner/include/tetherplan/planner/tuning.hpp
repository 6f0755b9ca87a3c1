// `tetherplan tune`: the controllers' parameters (PD gains, the composite's look-ahead and
// switching elevation, the acceptance radius, the speed) tuned against simulated flights by a
// derivative-free NLopt algorithm (Subplex: the objective is a mean over flights, piecewise smooth
// at best), on training seeds kept apart from the seeds the result is judged on.
// docs/optimizer.md reports a run and which tuned values were adopted as defaults.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tetherplan/control/executor.hpp"
#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/polyline.hpp"

namespace tetherplan::planner {

struct TuningRequest {
  control::ControllerKind controller = control::ControllerKind::kComposite;
  std::vector<model::Polyline> paths;  // the training missions (flown with --planning off)
  double interval_m = 1.0;             // their uniform waypoint spacing
  model::PlantParams plant;
  // Trial t flies in plant t mod |band| of the band around `plant` (band.seed: the request's), so
  // the tuned values hold for airframes that are not exactly the model.
  model::PlantBandOptions band;
  double smoothness_weight_m_per_deg = 0.01;
  int training_trials = 8;     // per path and evaluation of the objective
  int evaluation_trials = 40;  // per path, on the held-apart seeds
  int max_evaluations = 150;
  std::uint64_t seed = 0;
  // False: only the controller's gains are tuned; the plan's speed and acceptance radius stay at
  // the paper's 0.3 m/s and 0.4 m (the optimiser chooses those per leg anyway).
  bool tune_plan_settings = true;

  std::string Validate() const;
};

struct TunedParameter {
  std::string name;
  double lower = 0.0, upper = 0.0;
  double initial = 0.0, tuned = 0.0;
};

// Mean J, plus 1 per unit of non-completion (a trial that does not finish costs a metre of error).
struct TuningScore {
  double objective = 0.0;
  double completion_rate = 0.0;
  std::vector<double> per_trial;  // each trial's J + (1 - completed), in seed order
};

struct TuningResult {
  std::string algorithm;
  std::string status;  // NLopt's result, by name
  int evaluations = 0;
  std::vector<TunedParameter> parameters;
  TuningScore training_initial, training_tuned;      // on the training seeds
  TuningScore evaluation_initial, evaluation_tuned;  // on the held-apart seeds
  // The held-apart seeds' paired difference, initial - tuned (the same seeds fly both), and its
  // standard error.  The tuned parameters win when it exceeds two standard errors and completion
  // is no worse: a smaller difference is indistinguishable from the seeds' luck.
  double evaluation_gain = 0.0, evaluation_gain_se = 0.0;
  bool wins_on_evaluation = false;
  control::ExecutorOptions tuned;  // the executor options with the tuned values
  double tuned_speed_mps = 0.3, tuned_acceptance_radius_m = 0.4;

  std::string BriefReport() const;
};

// Throws Error(kUsage) for an invalid request.  A failure of NLopt keeps the best point it found
// (or the initial one): never a NaN.
TuningResult TuneController(const TuningRequest& request);

}  // namespace tetherplan::planner
