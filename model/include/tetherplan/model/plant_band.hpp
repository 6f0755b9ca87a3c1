// A band of plants around a nominal one: the airframe a plan will meet is never exactly the model,
// so the optimiser calibrates and verifies over plants whose lags, rate limits, gusts, drift and
// sensing noise are each off the nominal by up to a given fraction.
#pragma once

#include <cstdint>
#include <vector>

#include "tetherplan/model/plant_params.hpp"

namespace tetherplan::model {

struct PlantBandOptions {
  int plants = 8;          // the nominal plant first, then plants - 1 perturbed ones
  double fraction = 0.3;   // each perturbed field is scaled by a factor within [1 - f, 1 + f]
  std::uint64_t seed = 0;  // the perturbations are drawn from this seed

  // Empty when valid, else the field, its value and its limit.
  std::string Validate() const;
};

// The band: element 0 is `nominal` itself.  Each perturbed plant scales every perturbed field
// (reel and airframe time constants, rate and acceleration limits, gust std, localisation drift
// std, direction and length noise std; for a dynamic plant also its mass, attitude and motor lags,
// drag area and tether mass) by its own factor, stratified per field over the band (a Latin
// hypercube) so that even a small band spans the whole range.  Deterministic in the seed.
// Throws Error(kUsage) for invalid options.
std::vector<PlantParams> PlantBand(const PlantParams& nominal, const PlantBandOptions& options);

// `nominal` with every lag (the reel's and the airframe's time constants; the dynamic model's
// attitude and motor time constants) scaled by `lags`, every rate and acceleration limit (and the
// dynamic flight controller's speed) by `limits`, and every gust, drift and noise std by
// `disturbances`: the optimiser suite's `sluggish` and `nimble`.
PlantParams ScaledPlant(const PlantParams& nominal, double lags, double limits, double disturbances);

// The band's slow, disturbed corner: every lag (and the dynamic airframe's mass) `fraction` longer,
// every rate, acceleration and speed limit `fraction` lower, every gust, drift and noise std
// `fraction` larger, and the gusts and the drift `fraction` quicker.  A Latin hypercube spans each
// field's range but almost never all of them at once, and the plants a plan meets do (a crew's
// sluggish airframe on a gusty day): the safety verification flies this corner beside the band.
PlantParams StressedCorner(const PlantParams& nominal, double fraction);

}  // namespace tetherplan::model
