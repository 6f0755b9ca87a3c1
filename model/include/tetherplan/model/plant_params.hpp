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

// Which physics the plant simulates (docs/model.md).  Both take the same commands and give the
// same sensing; what differs is how the airframe and reel get from one to the other.
enum class PlantModel {
  kKinematic,  // each tether coordinate follows its commanded rate through a lag (KinematicPlant)
  kDynamic,    // a multirotor under forces, its own flight controller, a tension reel (DynamicPlant)
};
const char* ToString(PlantModel model);

// The dynamic plant's own parameters (docs/model.md gives each one's source).  Only the dynamic
// model reads them; the shared fields of PlantParams (rates, limits, wind, sensing) apply to both.
struct DynamicParams {
  // The airframe: a point mass under gravity, thrust, drag and the tether.
  double mass_kg = 1.0;
  double thrust_to_weight = 2.0;           // the thrust's upper bound over m g
  double max_tilt_deg = 35.0;              // the thrust's largest angle from the vertical
  double attitude_time_constant_s = 0.1;   // the thrust direction follows the commanded attitude
  double motor_time_constant_s = 0.03;     // the thrust magnitude follows its command
  double drag_area_m2 = 0.04;              // C_d A against the air's velocity (quadratic drag)
  double mean_wind_east_mps = 0.0;         // the mean wind, added to the gusts (x east, z north)
  double mean_wind_north_mps = 0.0;
  // The onboard flight controller: velocity loop -> acceleration -> attitude and thrust.
  double velocity_gain_per_s = 3.0;
  double velocity_integral_gain_per_s2 = 1.0;
  double max_speed_mps = 2.0;
  double observer_bandwidth_radps = 1.1;   // tether position and IMU fused by a complementary filter
  double accel_noise_std_mps2 = 0.06;      // the accelerometer's white noise per physics step
  double tension_noise_std_n = 0.05;       // the tension measurement's white noise
  // The reel: a drum in torque mode holding the tether's tension, its speed and acceleration bounded.
  double reel_tension_n = 3.0;
  double reel_drum_mass_kg = 0.1;          // the drum's inertia over its radius squared
  double reel_damping_ns_per_m = 0.5;      // the drum's viscous friction
  // The tether: straight chord, inextensible when taut, slack when shorter than paid out; its
  // weight loads the airframe and sags it (the sensed direction is the tangent at the airframe).
  double tether_mass_kg_per_m = 0.003;

  // Empty when valid, else the field, its value and its limit.
  std::string Validate() const;
};

struct PlantParams {
  PlantModel model = PlantModel::kKinematic;

  // Integration.  The plant integrates at a fixed step; controllers sample it at their own rate.
  double physics_rate_hz = 1000.0;

  // Axis dynamics: each axis follows its commanded rate through a first-order lag, under rate
  // and acceleration limits.  The reel is a stiff motor servo; the airframe tilts to move.
  // (The time constants and the angular acceleration are the kinematic model's only; the dynamic
  // model's rates are its flight controller's command limits, its reel's speed and acceleration.)
  double reel_time_constant_s = 0.08;
  double airframe_time_constant_s = 0.35;
  double max_length_rate_mps = 0.6;
  double max_elevation_rate_radps = 0.8;
  double max_azimuth_rate_radps = 0.8;
  double max_length_accel_mps2 = 3.0;
  double max_angular_accel_radps2 = 2.5;

  // Geometric limits.  The stabiliser needs a horizontal tension component, so the elevation
  // stops short of vertical; the ground stops it at 0.  (The elevation stops are the kinematic
  // model's; the dynamic model has the ground plane y = 0 and no stop near the vertical.)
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
  // Optional catenary sag (kinematic model): the tether at the airframe points this much below the
  // chord per metre of length (so the elevation it reads is above the chord's); the localiser
  // removes all but `catenary_residual_fraction` of it.  The dynamic model's sag comes from
  // DynamicParams::tether_mass_kg_per_m and the tension instead.
  double catenary_sag_deg_per_m = 0.0;
  double catenary_residual_fraction = 0.2;

  // Fault injection for tests and Monte Carlo runs.
  SensorFault sensor_fault = SensorFault::kNone;
  double sensor_fault_time_s = 0.0;

  // Read by the dynamic model only.
  DynamicParams dynamic;

  // Empty when valid, else one sentence naming the field, its value and the limit it breaks.
  std::string Validate() const;
  bool IsValid(std::string* why = nullptr) const;
};

// Reads a JSON object of PlantParams fields (any subset; unknown keys, wrong types and invalid
// values are errors).  "model" is "kinematic" (the default) or "dynamic"; the dynamic model's keys
// sit in the same flat object, and a key that the named model does not read is an error.  Throws tetherplan::Error(kMalformedInput) naming `source` and the key.
PlantParams ParsePlantParamsJson(const std::string& text, const std::string& source);
// Writes every field the plant's model reads, for reproducibility records.
std::string PlantParamsToJson(const PlantParams& params);

}  // namespace tetherplan::model
