// The plant-aware prediction model: one model for any path and any plant inside the band it was
// trained on, calibrated offline by a campaign (`tetherplan calibrate`, campaign/calibration.hpp)
// instead of per plan.  Per leg and primitive it predicts the leg's mean cross-track error, its
// mean angular difference and the chance that the leg is not finished, from
//   - the design: the waypoint count, the speed, the acceptance radius (the plan's variables);
//   - the leg's geometry in tether coordinates: its length, the tether states at its ends, the
//     azimuth it sweeps, the turns at both corners, how close it passes to the reel's axis and to
//     the apex, and the position primitive's exact bow (ExactBow);
//   - the plant's own fields: lags, rate and acceleration limits, gusts, drift, sensing noise and,
//     for the dynamic model, the airframe's mass, lags, drag and the tether's weight.
// The model kind (kinematic or dynamic) is one model file each (data/models/).  The functions are
// small networks (leg_network.hpp): smooth, with exact gradients and Hessians for Ipopt.
//
// A plan's predicted J over a band of plants is the mean over the band of each plant's
// length-weighted J, J = sum_i l_i (e_i + w a_i + P u_i) / sum_i l_i, with u the unfinished
// chance and P kUnfinishedPenaltyM: a leg the plant cannot finish (the kinematic plant's apex trap,
// docs/results.md) costs more than any error it could fly with.
#pragma once

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/planner/leg_network.hpp"
#include "tetherplan/planner/prediction_model.hpp"

namespace tetherplan::planner {

// The model's raw inputs for one leg, choice and plant, with their derivatives over the choice's
// (segments, speed, radius).  Names: LegModelInputNames().
// `controller` is the executor's: the composite guards the apex (position control, a look-ahead
// and a recovery near it), the paper's pure primitives do not.
std::vector<NetworkInput> LegModelInputs(const LegGeometry& leg, const LegChoice& choice,
                                         const model::PlantParams& plant, control::ControllerKind controller);
const std::vector<std::string>& LegModelInputNames();

// The inputs that depend on the choice come first (LegModelInputs' first kChoiceInputs): the rest
// are fixed for a leg, a plant and a controller, and PlantAwareModel::Prepare folds them once.
inline constexpr int kChoiceInputs = 9;

// The outputs: 0 the leg's mean cross-track error (m), 1 its mean angular difference (deg),
// 2 the chance it is not finished.
inline constexpr int kLegModelOutputs = 3;
inline constexpr double kUnfinishedPenaltyM = 1.0;

// The plant fields the model reads, in a fixed order (its inputs' and a calibration campaign's
// draws'): the 13 every plant model has, then the dynamic airframe's 6.  For the kinematic model the
// dynamic ones never vary, and the network ignores them.
struct PlantFeatureFieldList {
  std::vector<std::pair<const char*, double model::PlantParams::*>> shared;
  std::vector<std::pair<const char*, double model::DynamicParams::*>> dynamic;
};
const PlantFeatureFieldList& PlantFeatureFields();

// Those fields by name ("dynamic." before the airframe's), with their values; the band a model was
// trained on is the range of each.
std::vector<std::pair<std::string, double>> PlantFeatureValues(const model::PlantParams& plant);

// A leg prepared for an optimisation over a band of plants: per primitive (0 velocity,
// 1 position) and plant, the hidden units' pre-activations from the inputs the choice does not
// change (PlantAwareModel::Prepare).
struct PreparedLeg {
  std::array<std::vector<std::vector<double>>, 2> preactivation;
};

struct PlantAwareModel {
  model::PlantModel plant_model = model::PlantModel::kKinematic;
  LegNetwork velocity, position;
  // The trained band: each plant field's least and greatest value in the campaign.
  std::map<std::string, std::pair<double, double>> trained_band;
  // How it was made: the campaign's JSON text, its seed and the command line; and the fit.
  std::string campaign_json, command;
  std::uint64_t seed = 0;
  long observations = 0, flights = 0;
  std::vector<double> velocity_held_out_rms, position_held_out_rms;  // per output

  bool empty() const { return velocity.empty() || position.empty(); }

  // Empty when `plant` lies inside the trained band (and is of the model's kind), else why not:
  // the field, its value and the band's range.
  std::string OutsideBand(const model::PlantParams& plant) const;

  // One leg's J = e + w a + P u and its derivatives over (segments, speed, radius, share), the
  // mean over `plants` (a band), blended over the primitives by the velocity share.
  LegObjective Leg(const LegGeometry& leg, const LegChoice& choice, const std::vector<model::PlantParams>& plants,
                   control::ControllerKind controller, double weight_m_per_deg) const;
  PreparedLeg Prepare(const LegGeometry& leg, const std::vector<model::PlantParams>& plants,
                      control::ControllerKind controller) const;
  // Leg() from a prepared leg (the same value, gradient and Hessian, several times faster);
  // without `derivatives` only the values are filled.
  LegObjective Leg(const LegGeometry& leg, const PreparedLeg& prepared, const LegChoice& choice,
                   const std::vector<model::PlantParams>& plants, double weight_m_per_deg, bool derivatives) const;
  // Leg()'s values at `count` velocity shares of one choice (out[i] at shares[i]), both
  // primitives evaluated once: a grid that offers each point at both shares pays for one.
  void LegAtShares(const LegGeometry& leg, const PreparedLeg& prepared, const LegChoice& choice,
                   const std::vector<model::PlantParams>& plants, double weight_m_per_deg, const double* shares,
                   int count, LegObjective* out) const;

 private:
  // Each primitive's band mean (0 velocity, 1 position) from a prepared leg.
  std::array<PrimitiveObjective, 2> Primitives(const LegGeometry& leg, const PreparedLeg& prepared,
                                               const LegChoice& choice, const std::vector<model::PlantParams>& plants,
                                               double weight_m_per_deg, bool derivatives) const;
};

// The choice the plant-aware model is asked about for a leg as the plan flies it.  A composite
// leg near the apex that the plan gives no primitive of its own (`velocity_allowed` false: a
// uniform plan's, BuildWaypoints) flies velocity control on its sub-legs away from the apex and
// the guard's look-ahead position control near it, whatever its share.  Where it keeps out of the
// guard's exit radius round the reel's axis, that is what the campaign's guarded velocity legs
// fly (velocity control until the guard takes over, with the look-ahead), not its position legs,
// which aim at every waypoint away from the apex, bowing the more the sparser they are: such a
// leg is predicted as a guarded velocity leg (share 1).  A leg that comes within the exit radius
// (path 2's, over the reel) is predicted as a position leg, as before: there the plan's sub-legs
// switch to position control before the guard would, where velocity control's rates grow as
// 1 / (L cos theta), and the campaign's position legs fly what the plan does.  Every other leg as
// chosen.
LegChoice AsFlown(const LegGeometry& leg, const LegChoice& choice, control::ControllerKind controller,
                  const control::SingularityGuard& guard);
// Whether AsFlown sets a guarded choice's share for this leg whatever the choice offers.
inline bool AsFlownFixesShare(const LegGeometry& leg, control::ControllerKind controller) {
  return controller == control::ControllerKind::kComposite && !leg.velocity_allowed;
}

std::string PlantAwareModelToJson(const PlantAwareModel& model);
// Throws Error(kMalformedInput) naming `source` on a malformed file, or inputs that are not this
// build's (LegModelInputNames).
PlantAwareModel ParsePlantAwareModelJson(const std::string& text, const std::string& source);

// The shipped model for a plant kind: data/models/<kind>.json, embedded in the library when it was
// built (so an installed package and the Python module have it without a data directory).  Empty
// when the build had none.
const PlantAwareModel& ShippedModel(model::PlantModel kind);

}  // namespace tetherplan::planner
