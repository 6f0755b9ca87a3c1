// The optimiser's prediction: per leg of the reference (corner to corner), the cross-track error
// and angular difference a plan will produce, as smooth functions of what the plan chooses for the
// leg — the waypoint count (relaxed to a real number), the speed, the acceptance radius and the
// primitive — and of the leg's geometry.
//
// What geometry fixes is computed exactly: the position primitive drives (L, theta, phi) along a
// straight line in tether coordinates, which is an arc in space (the paper's Fig. 6 and the
// semicircle of Fig. 10); its mean distance from the chord between two waypoints is evaluated on
// the leg itself.  What cannot be computed — the response to gusts, the sensing jitter, the
// localisation drift's floor, the primitives' lag and overshoot — is calibrated by weighted least
// squares on simulated flights (FitPredictionModel).  docs/optimizer.md has the model and its fit.
//
// The metrics are arc-length means, so the whole plan's J is the length-weighted mean of the
// legs' J: J = sum_i l_i (e_i + w a_i) / sum_i l_i.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "tetherplan/control/executor.hpp"
#include "tetherplan/control/flight.hpp"
#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/polyline.hpp"

namespace tetherplan::planner {

using model::Vec3;

// A leg of the reference as the prediction sees it.
struct LegGeometry {
  Vec3 start = Vec3::Zero(), end = Vec3::Zero();
  double length_m = 0.0;
  // The reference's turn at the leg's start corner (0 for the first leg): the UAV makes that turn
  // while flying towards this leg's first waypoint, so its error and its angles fall in this leg.
  double start_turn_rad = 0.0;
  // The turn at its end corner (0 for the last leg): the UAV starts it within the acceptance
  // radius of that corner, so its cut falls partly in this leg.
  double end_turn_rad = 0.0;
  bool first = false, last = false;
  // Where the leg lies in tether coordinates (the plant-aware model's geometry): the tether
  // states at its ends, the azimuth it sweeps (the short way), and over its length the least
  // tether length, the least horizontal radius L cos(theta) (how close it passes to the reel's
  // axis, the singularity) and the greatest elevation (how close it comes to the apex).
  model::TetherState start_state, end_state;
  double azimuth_sweep_rad = 0.0;
  double min_length_m = 0.0, min_axis_radius_m = 0.0, max_elevation_rad = 0.0;
  // Composite: false when the leg comes within the singularity guard's thresholds, where the leg
  // is flown by position control (planner::AssignModes' rule).
  bool velocity_allowed = true;
  // Bounds of the choice (docs/optimizer.md): the count keeps sub-segments >= min_interval_m; the
  // speed stays within what the plant can follow along the leg and --max-speed.
  double max_segments = 1.0;
  double min_speed_mps = 0.15, max_speed_mps = 0.6;
  double min_acceptance_radius_m = 0.2, max_acceptance_radius_m = 0.8;
  // The position primitive's geometric bow, the mean distance of the tether-space straight line
  // from the chord over the leg's sub-segments, as the smooth function bow(x) = c / (x^2 + d) of
  // the count x, fitted to the exact values at x = 1..8 (ExactBow).
  double bow_c = 0.0, bow_d = 0.0;
  double Bow(double segments) const { return bow_c / (segments * segments + bow_d); }
};

// What the plan chooses for a leg: the optimisation's variables.
struct LegChoice {
  double segments = 1.0;  // waypoint intervals along the leg (continuous in the optimisation)
  double speed_mps = 0.3;
  double acceptance_radius_m = 0.4;
  double velocity_share = 1.0;  // 1: velocity primitive, 0: position (relaxed to [0, 1])
  // Composite velocity legs: false flies the leg through the apex without the guard
  // (control::Waypoint::guarded), a discrete choice made when the counts are rounded.
  bool guarded = true;
};

// Exact mean distance between the tether-space straight lines and the chords when a -> b is split
// into `segments` equal parts (16 points per part).
double ExactBow(const Vec3& a, const Vec3& b, int segments);

struct LegBounds {
  double min_interval_m = 0.15;
  double max_speed_mps = 0.6;  // --max-speed; further capped per leg by the plant (DescribeLegs)
  double min_speed_mps = 0.15;
  double min_acceptance_radius_m = 0.2;
  double max_acceptance_radius_m = 0.8;

  std::string Validate() const;
};

// The legs of a reference for a controller in a plant.
std::vector<LegGeometry> DescribeLegs(const model::Polyline& reference, control::ControllerKind controller,
                                      const control::SingularityGuard& guard, const model::PlantParams& plant,
                                      const LegBounds& bounds);

// One primitive's calibrated model.  Feature vectors (docs/optimizer.md):
//   e^2 = c . [1, bow(x)^2, x / l, r^2, r^3 sin(beta/2) / l, v^2, 1 / v]
//   a   = g . [1, x / l, 0.1 beta_deg / l, 1 / v, v]
// with x the count, l the leg length, r the acceptance radius, v the speed, beta the start turn.
// Position control ignores the speed: its speed features are not fitted (coefficients 0).
inline constexpr int kErrorFeatures = 7;
inline constexpr int kAngleFeatures = 5;
struct PrimitiveFit {
  std::array<double, kErrorFeatures> error{};  // m^2 per feature unit, all >= 0
  std::array<double, kAngleFeatures> angle{};  // deg per feature unit, all >= 0
  int observations = 0;
  double error_rms_residual_m = 0.0;   // of e, on the fitting data
  double angle_rms_residual_deg = 0.0;
};

// The value, gradient and Hessian of a leg's J with respect to (segments, speed, radius, share).
struct LegObjective {
  double value = 0.0;
  double error_m = 0.0, angle_deg = 0.0;  // the blend's e and a
  std::array<double, 4> gradient{};
  std::array<std::array<double, 4>, 4> hessian{};
};

// One primitive's J = e + w a on a leg with its gradient and Hessian over (segments, speed,
// radius), and the blend of a leg's two primitives by the composite's velocity share s: linear in
// s (J = s J_v + (1 - s) J_p), so the share's derivatives are the primitives' differences.  Both
// prediction models (this one and plant_aware_model.hpp) blend through it.
struct PrimitiveObjective {
  double value = 0.0, error_m = 0.0, angle_deg = 0.0;
  std::array<double, 3> gradient{};
  std::array<std::array<double, 3>, 3> hessian{};
};
LegObjective BlendPrimitives(const PrimitiveObjective& velocity, const PrimitiveObjective& position, double share);

struct PredictionModel {
  control::ControllerKind controller = control::ControllerKind::kComposite;
  PrimitiveFit velocity, position;

  // The leg's J = e + w a, blended over the primitives by the velocity share.
  LegObjective Leg(const LegGeometry& leg, const LegChoice& choice, double weight_m_per_deg) const;
  struct Totals {
    double objective = 0.0, error_m = 0.0, angle_deg = 0.0;
  };
  // The plan's prediction: length-weighted means over the legs.
  Totals Plan(const std::vector<LegGeometry>& legs, const std::vector<LegChoice>& choices,
              double weight_m_per_deg) const;
};

// The length-weighted means of a plan's legs (J, error, angle); leg_objective(i) is leg i's.
template <class LegObjectiveOf>
PredictionModel::Totals PlanTotals(const std::vector<LegGeometry>& legs, LegObjectiveOf leg_objective) {
  PredictionModel::Totals t;
  double total_length = 0.0;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const LegObjective o = leg_objective(i);
    t.objective += legs[i].length_m * o.value;
    t.error_m += legs[i].length_m * o.error_m;
    t.angle_deg += legs[i].length_m * o.angle_deg;
    total_length += legs[i].length_m;
  }
  if (total_length > 0.0) {
    t.objective /= total_length;
    t.error_m /= total_length;
    t.angle_deg /= total_length;
  }
  return t;
}

// What one leg of one simulated flight measured, with what it flew.
struct LegObservation {
  int leg = 0;
  LegChoice choice;  // velocity_share 0 or 1
  double error_m = 0.0;
  double angle_deg = 0.0;
};

// The waypoints of a plan whose leg i is split into round(choices[i].segments) parts, each
// waypoint carrying its leg's speed, radius and primitive (share >= 0.5: velocity); the final
// waypoint keeps `final_acceptance_radius_m`.  first_index[i] is the index of leg i's start corner.
// A composite leg that comes near the apex (not velocity_allowed) gets planner::AssignModes' rule
// sub-leg by sub-leg, so that a uniform choice is exactly the plan `--spacing uniform:H` writes.
control::WaypointList BuildWaypoints(const std::vector<LegGeometry>& legs, const std::vector<LegChoice>& choices,
                                     control::ControllerKind controller, double final_acceptance_radius_m,
                                     std::vector<int>* first_index = nullptr,
                                     const control::SingularityGuard& guard = {});

// Splits a flight's ground truth into its legs (by the waypoint being flown to) and measures each
// leg it finished: the mean cross-track error to the whole reference and the mean angular
// difference, exactly as control/metrics computes them for a whole flight.
std::vector<LegObservation> ObserveLegs(const control::FlightRecord& record, const model::Polyline& reference,
                                        const std::vector<LegGeometry>& legs, const std::vector<LegChoice>& choices,
                                        const std::vector<int>& first_index);

// Weighted (by leg length) non-negative least squares for each primitive's coefficients.
PredictionModel FitPredictionModel(control::ControllerKind controller, const std::vector<LegGeometry>& legs,
                                   const std::vector<LegObservation>& observations);

}  // namespace tetherplan::planner
