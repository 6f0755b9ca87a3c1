#include "tetherplan/model/plant_band.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"

namespace tetherplan::model {

std::string PlantBandOptions::Validate() const {
  std::ostringstream os;
  if (plants < 1 || plants > 1000)
    os << "plant band size " << plants << " must be within [1, 1000]";
  else if (!(std::isfinite(fraction) && fraction >= 0.0 && fraction <= 0.9))
    os << "plant band fraction " << fraction << " must be within [0, 0.9]";
  return os.str();
}

std::vector<PlantParams> PlantBand(const PlantParams& nominal, const PlantBandOptions& options) {
  const std::string why = options.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, why);
  std::vector<PlantParams> band(static_cast<std::size_t>(options.plants), nominal);
  const int perturbed = options.plants - 1;
  if (perturbed == 0 || options.fraction == 0.0) return band;

  // The fields the band perturbs, in a fixed order (the draw order is part of determinism).
  double PlantParams::*fields[] = {
      &PlantParams::reel_time_constant_s,     &PlantParams::airframe_time_constant_s,
      &PlantParams::max_length_rate_mps,      &PlantParams::max_elevation_rate_radps,
      &PlantParams::max_azimuth_rate_radps,   &PlantParams::max_length_accel_mps2,
      &PlantParams::max_angular_accel_radps2, &PlantParams::gust_std_mps,
      &PlantParams::localisation_drift_std_m, &PlantParams::direction_noise_std_deg,
      &PlantParams::length_noise_std_m,
  };
  Rng rng(DeriveSeed(options.seed, 0x62616e64));  // "band"
  // Latin hypercube: one factor per stratum of [-1, 1], the strata shuffled (Fisher-Yates).
  auto factors = [&] {
    std::vector<double> u(static_cast<std::size_t>(perturbed));
    for (int k = 0; k < perturbed; ++k) u[k] = -1.0 + 2.0 * (k + rng.Uniform01()) / perturbed;
    for (int k = perturbed - 1; k > 0; --k) {
      const int j = static_cast<int>(rng.NextU64() % static_cast<std::uint64_t>(k + 1));
      std::swap(u[k], u[j]);
    }
    for (double& f : u) f = 1.0 + options.fraction * f;
    return u;
  };
  for (double PlantParams::*field : fields) {
    const std::vector<double> u = factors();
    for (int k = 0; k < perturbed; ++k) band[k + 1].*field = nominal.*field * u[k];
  }
  if (nominal.model != PlantModel::kDynamic) return band;
  // The dynamic airframe's physics too (after the shared fields, so a kinematic band is unchanged):
  // its mass, its attitude and motor lags, its drag and the tether's weight.  The flight
  // controller's gains and the reel's setpoint are the user's own settings, not perturbed.
  double DynamicParams::*dynamic_fields[] = {&DynamicParams::mass_kg, &DynamicParams::attitude_time_constant_s,
                                             &DynamicParams::motor_time_constant_s, &DynamicParams::drag_area_m2,
                                             &DynamicParams::tether_mass_kg_per_m};
  for (double DynamicParams::*field : dynamic_fields) {
    const std::vector<double> u = factors();
    for (int k = 0; k < perturbed; ++k) band[k + 1].dynamic.*field = nominal.dynamic.*field * u[k];
  }
  return band;
}

PlantParams ScaledPlant(const PlantParams& nominal, double lags, double limits, double disturbances) {
  PlantParams p = nominal;
  for (double PlantParams::*lag : {&PlantParams::reel_time_constant_s, &PlantParams::airframe_time_constant_s})
    p.*lag *= lags;
  p.dynamic.attitude_time_constant_s *= lags;
  p.dynamic.motor_time_constant_s *= lags;
  for (double PlantParams::*limit :
       {&PlantParams::max_length_rate_mps, &PlantParams::max_elevation_rate_radps, &PlantParams::max_azimuth_rate_radps,
        &PlantParams::max_length_accel_mps2, &PlantParams::max_angular_accel_radps2})
    p.*limit *= limits;
  p.dynamic.max_speed_mps *= limits;
  for (double PlantParams::*disturbance : {&PlantParams::gust_std_mps, &PlantParams::localisation_drift_std_m,
                                           &PlantParams::direction_noise_std_deg, &PlantParams::length_noise_std_m})
    p.*disturbance *= disturbances;
  return p;
}

PlantParams StressedCorner(const PlantParams& nominal, double fraction) {
  PlantBandOptions band;  // the band's own limits on its fraction, and its message
  band.fraction = fraction;
  const std::string why = band.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, why);
  PlantParams p = ScaledPlant(nominal, 1.0 + fraction, 1.0 - fraction, 1.0 + fraction);
  // Beyond the scaled groups: a heavier dynamic airframe, and quicker gusts and drift.
  p.dynamic.mass_kg *= 1.0 + fraction;
  p.gust_time_constant_s *= 1.0 - fraction;
  p.localisation_drift_time_constant_s *= 1.0 - fraction;
  return p;
}

}  // namespace tetherplan::model
