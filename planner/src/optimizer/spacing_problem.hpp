// The density optimisation as a problem in the project's types: minimise the prediction model's J
// over every leg's (segments, speed, acceptance radius, velocity share) within the legs' bounds.
// Solved by Ipopt (ipopt_solver.cpp); NLopt's global algorithms cross-check it (nlopt_global.cpp).
// Private to the planner.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "tetherplan/control/parallel.hpp"
#include "tetherplan/planner/plant_aware_model.hpp"
#include "tetherplan/planner/prediction_model.hpp"

namespace tetherplan::planner::internal {

inline constexpr int kVariablesPerLeg = 4;  // segments, speed, radius, velocity share
// Below this many legs a parallel evaluation costs more than it saves (a plant-aware leg over an
// 8-plant band is about 15 us with its derivatives).
inline constexpr std::size_t kParallelLegs = 24;

// What the optimiser predicts with: the shipped plant-aware model over the plan's band of plants
// (plant_aware_model.hpp), or the model calibrated on this plan's own flights.
struct Predictor {
  const PredictionModel* per_plan = nullptr;
  const PlantAwareModel* plant_aware = nullptr;
  const std::vector<model::PlantParams>* band = nullptr;  // with plant_aware
  control::ControllerKind controller = control::ControllerKind::kComposite;
  control::SingularityGuard guard;  // the executor's: which legs AsFlown predicts as guarded velocity legs

  // Legs prepared for the plant-aware model, by address (Prepare): the legs the optimiser asks
  // about many times over.  Others are evaluated from scratch.
  std::map<const LegGeometry*, PreparedLeg> prepared;
  void Prepare(const std::vector<LegGeometry>& legs) {
    if (plant_aware)
      for (const LegGeometry& leg : legs) prepared[&leg] = plant_aware->Prepare(leg, *band, controller);
  }

  // The leg's J with its derivatives, or (derivatives false) its value, error and angle only.
  LegObjective Leg(const LegGeometry& leg, const LegChoice& choice, double weight_m_per_deg,
                   bool derivatives = true) const {
    if (!plant_aware) return per_plan->Leg(leg, choice, weight_m_per_deg);
    // An unguarded leg flies as the paper's velocity control does: the model's pure primitive.
    if (!choice.guarded) return plant_aware->Leg(leg, choice, *band, control::ControllerKind::kVelocity, weight_m_per_deg);
    const LegChoice flown = AsFlown(leg, choice, controller, guard);
    const auto it = prepared.find(&leg);
    return it != prepared.end() ? plant_aware->Leg(leg, it->second, flown, *band, weight_m_per_deg, derivatives)
                                : plant_aware->Leg(leg, flown, *band, controller, weight_m_per_deg);
  }
  // Leg()'s values (no derivatives) at `count` velocity shares of one choice: a prepared leg's
  // primitives are evaluated once for all of them.
  void LegAtShares(const LegGeometry& leg, const LegChoice& choice, double weight_m_per_deg, const double* shares,
                   int count, LegObjective* out) const {
    // A leg AsFlown predicts at one share whatever is offered is evaluated by Leg().
    const bool one_share = AsFlownFixesShare(leg, controller);
    const auto it = plant_aware && choice.guarded && !one_share ? prepared.find(&leg) : prepared.end();
    if (it != prepared.end()) {
      plant_aware->LegAtShares(leg, it->second, choice, *band, weight_m_per_deg, shares, count, out);
      return;
    }
    for (int i = 0; i < count; ++i) {
      LegChoice c = choice;
      c.velocity_share = shares[i];
      out[i] = Leg(leg, c, weight_m_per_deg, false);
    }
  }
  // Whether evaluating this many legs is worth a team of threads: the plant-aware model's legs
  // (two networks over a band of plants, about 15 us each) from kParallelLegs on; the per-plan
  // model's (a few polynomials, well under a microsecond) never.
  bool EvaluationsPayForThreads(std::size_t legs) const { return plant_aware != nullptr && legs >= kParallelLegs; }
  // The plan's J, cross-track error and angle: length-weighted means over the legs.
  PredictionModel::Totals Plan(const std::vector<LegGeometry>& legs, const std::vector<LegChoice>& choices,
                               double weight_m_per_deg) const;
};

struct SpacingProblem {
  Predictor model;
  const std::vector<LegGeometry>* legs = nullptr;
  double smoothness_weight_m_per_deg = 0.01;
  // A tiny pull towards the nominal speed, so that a leg whose J does not depend on its speed
  // (position control) has a unique optimum instead of a flat direction.
  double nominal_speed_mps = 0.3;
  double speed_regularisation = 1e-6;

  int variables() const { return kVariablesPerLeg * static_cast<int>(legs->size()); }
  // Lower and upper bounds of variable k; equal bounds fix it (position legs' speed and share).
  void Bounds(std::vector<double>& lower, std::vector<double>& upper) const;
  // The objective (model J plus the regularisation) and, when asked, its gradient and the
  // lower triangle of its block-diagonal Hessian (10 entries per leg, in HessianStructure order).
  // The legs are evaluated on `team` when there is one (Predictor::EvaluationsPayForThreads decides).
  double Evaluate(const double* x, double* gradient, double* hessian_values,
                  control::WorkerTeam* team = nullptr) const;
  static void HessianStructure(int legs, int* rows, int* cols);
  static int HessianEntries(int legs) { return 10 * legs; }

  static std::vector<double> Pack(const std::vector<LegChoice>& choices);
  static std::vector<LegChoice> Unpack(const double* x, int legs);
};

// Calls job(i) for every leg i: on the team when there is one, else in this thread
// (each job writes only its own leg's results).
void ForEachLeg(std::size_t legs, const std::function<void(int)>& job, control::WorkerTeam* team);

struct IpoptSettings {
  double max_cpu_time_s = 1.0;
  int max_iterations = 200;
  double tolerance = 1e-8;
  // Runs Ipopt's second-order derivative checker and writes its report to this file (tests).
  std::string derivative_test_file;
};

struct IpoptOutcome {
  bool succeeded = false;          // Solve_Succeeded or Solved_To_Acceptable_Level
  std::string status = "not_run";  // Ipopt's ApplicationReturnStatus, by name
  int iterations = 0;
  double objective = 0.0;  // model J at the solution (without the regularisation)
  std::vector<LegChoice> choices;
  std::string message;
};

// Ipopt's start as MakePlan solves: the best point of a coarse grid, leg by leg (optimizer.cpp).
std::vector<LegChoice> GridStart(const SpacingProblem& problem);

// Solves from `start`.  Serialised process-wide: Ipopt 3.11's MUMPS is not thread-safe, and a
// mutex around OptimizeTNLP alone was not enough (../shared/docs/dependencies.md), so one lock is
// held over the application's whole life.  Never throws for a solver failure.
IpoptOutcome SolveWithIpopt(const SpacingProblem& problem, const std::vector<LegChoice>& start,
                            const IpoptSettings& settings);

struct GlobalOutcome {
  bool succeeded = false;
  std::string algorithm;
  int evaluations = 0;
  double objective = 0.0;
  std::vector<LegChoice> choices;
};
// NLopt's DIRECT-L over the whole box, then a local BOBYQA polish: a derivative-free global
// optimum of the same problem, to cross-check Ipopt's.
GlobalOutcome SolveGloballyWithNlopt(const SpacingProblem& problem, int max_evaluations);

}  // namespace tetherplan::planner::internal
