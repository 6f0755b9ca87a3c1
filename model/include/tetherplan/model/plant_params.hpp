// Parameters of the simulated tether plant, validated in one place (Ceres-style IsValid) and
// readable from JSON for `tetherplan simulate --plant`.  docs/model.md gives each default's source.
#pragma once

#include <cstdint>
#include <string>

namespace tetherplan::model {

enum class SensorFault {
  kNone,
  kNonFinite,  // from fault_time_s on, every reading is NaN
  kFrozen,     // from fault_time_s on, every reading repeats the last one before it
};
const char* ToString(SensorFault fault);

struct PlantParams {
  // Integration.  The plant integrates at a fixed step; controllers sample it at their own rate.
  double physics_rate_hz = 1000.0;

  // Axis dynamics: each axis follows its commanded rate through a first-order lag, under rate
  // and acceleration limits.  The reel is a stiff motor servo; the airframe tilts to move.
  double reel_time_constant_s = 0.08;
  double airframe_time_constant_s = 0.35;
  double max_length_rate_mps = 0.6;
  double max_elevation_rate_radps = 0.8;
  double max_azimuth_rate_radps = 0.8;
  double max_length_accel_mps2 = 3.0;
  double max_angular_accel_radps2 = 2.5;

  // Geometric limits.  The stabiliser needs a horizontal tension component, so the elevation
  // stops short of vertical; the ground stops it at 0.
  double min_length_m = 0.5;
  double max_length_m = 45.0;
  double min_elevation_deg = 0.0;
  double max_elevation_deg = 85.0;

  // Wind: each component of the gust velocity is an Ornstein-Uhlenbeck process.
  double gust_std_mps = 0.04;
  double gust_time_constant_s = 2.0;

  // Sensing.  The encoder's length noise; the tether direction's isotropic angular noise (so the
  // azimuth degrades like 1/cos(theta)); the localisation error left by catenary compensation, a
  // slowly drifting Cartesian offset (Ornstein-Uhlenbeck per axis).
  double length_noise_std_m = 0.005;
  double direction_noise_std_deg = 0.4;
  double localisation_drift_std_m = 0.14;
  double localisation_drift_time_constant_s = 8.0;
  // Optional catenary sag: the tether at the airframe points this much below the chord per metre
  // of length; the localiser removes all but `catenary_residual_fraction` of it.
  double catenary_sag_deg_per_m = 0.0;
  double catenary_residual_fraction = 0.2;

  // Fault injection for tests and Monte Carlo runs.
  SensorFault sensor_fault = SensorFault::kNone;
  double sensor_fault_time_s = 0.0;

  // Empty when valid, else one sentence naming the field, its value and the limit it breaks.
  std::string Validate() const;
  bool IsValid(std::string* why = nullptr) const;
};

// Reads a JSON object of PlantParams fields (any subset; unknown keys, wrong types and invalid
// values are errors).  Throws tetherplan::Error(kMalformedInput) naming `source` and the key.
PlantParams ParsePlantParamsJson(const std::string& text, const std::string& source);
// Writes every field, for reproducibility records.
std::string PlantParamsToJson(const PlantParams& params);

}  // namespace tetherplan::model
