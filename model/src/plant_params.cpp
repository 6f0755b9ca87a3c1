#include "tetherplan/model/plant_params.hpp"

#include <cmath>
#include <sstream>

namespace tetherplan::model {

const char* ToString(SensorFault fault) {
  switch (fault) {
    case SensorFault::kNone:
      return "none";
    case SensorFault::kNonFinite:
      return "non_finite";
    case SensorFault::kFrozen:
      return "frozen";
  }
  return "none";
}

const char* ToString(PlantModel model) {
  return model == PlantModel::kDynamic ? "dynamic" : "kinematic";
}

namespace {

// Collects the first broken limit as "field = value, must be ...".
class Checker {
 public:
  void Positive(const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0)) Fail(field, v, "must be finite and > 0");
  }
  void NonNegative(const char* field, double v) {
    if (!(std::isfinite(v) && v >= 0.0)) Fail(field, v, "must be finite and >= 0");
  }
  void InRange(const char* field, double v, double lo, double hi) {
    if (!(std::isfinite(v) && v >= lo && v <= hi)) {
      std::ostringstream limit;
      limit << "must be within [" << lo << ", " << hi << "]";
      Fail(field, v, limit.str());
    }
  }
  void Less(const char* lo_field, double lo, const char* hi_field, double hi) {
    if (message_.empty() && !(lo < hi)) {
      std::ostringstream os;
      os << lo_field << " = " << lo << " must be < " << hi_field << " = " << hi;
      message_ = os.str();
    }
  }
  void Fail(const char* field, double v, const std::string& limit) {
    if (!message_.empty()) return;
    std::ostringstream os;
    os << field << " = " << v << " " << limit;
    message_ = os.str();
  }
  const std::string& message() const { return message_; }

 private:
  std::string message_;
};

}  // namespace

std::string DynamicParams::Validate() const {
  Checker c;
  c.InRange("mass_kg", mass_kg, 0.05, 50.0);
  c.InRange("thrust_to_weight", thrust_to_weight, 1.05, 10.0);
  c.InRange("max_tilt_deg", max_tilt_deg, 5.0, 80.0);
  c.InRange("attitude_time_constant_s", attitude_time_constant_s, 1e-3, 5.0);
  c.InRange("motor_time_constant_s", motor_time_constant_s, 1e-3, 5.0);
  c.InRange("drag_area_m2", drag_area_m2, 0.0, 10.0);
  c.InRange("mean_wind_east_mps", mean_wind_east_mps, -30.0, 30.0);
  c.InRange("mean_wind_north_mps", mean_wind_north_mps, -30.0, 30.0);
  c.InRange("velocity_gain_per_s", velocity_gain_per_s, 0.05, 50.0);
  c.InRange("velocity_integral_gain_per_s2", velocity_integral_gain_per_s2, 0.0, 50.0);
  c.InRange("max_speed_mps", max_speed_mps, 0.05, 20.0);
  c.InRange("observer_bandwidth_radps", observer_bandwidth_radps, 0.05, 20.0);
  c.InRange("accel_noise_std_mps2", accel_noise_std_mps2, 0.0, 10.0);
  c.InRange("tension_noise_std_n", tension_noise_std_n, 0.0, 100.0);
  c.InRange("reel_tension_n", reel_tension_n, 0.01, 500.0);
  c.InRange("reel_drum_mass_kg", reel_drum_mass_kg, 1e-3, 100.0);
  c.InRange("reel_damping_ns_per_m", reel_damping_ns_per_m, 0.0, 1000.0);
  c.InRange("tether_mass_kg_per_m", tether_mass_kg_per_m, 0.0, 1.0);
  return c.message();
}

std::string PlantParams::Validate() const {
  Checker c;
  c.InRange("physics_rate_hz", physics_rate_hz, 100.0, 1e6);
  c.Positive("reel_time_constant_s", reel_time_constant_s);
  c.Positive("airframe_time_constant_s", airframe_time_constant_s);
  c.Positive("max_length_rate_mps", max_length_rate_mps);
  c.Positive("max_elevation_rate_radps", max_elevation_rate_radps);
  c.Positive("max_azimuth_rate_radps", max_azimuth_rate_radps);
  c.Positive("max_length_accel_mps2", max_length_accel_mps2);
  c.Positive("max_angular_accel_radps2", max_angular_accel_radps2);
  c.Positive("min_length_m", min_length_m);
  c.Positive("max_length_m", max_length_m);
  c.Less("min_length_m", min_length_m, "max_length_m", max_length_m);
  c.InRange("min_elevation_deg", min_elevation_deg, -90.0, 90.0);
  // Vertical itself is excluded: the stabiliser needs a horizontal tension component.
  c.InRange("max_elevation_deg", max_elevation_deg, -90.0, 89.9);
  c.Less("min_elevation_deg", min_elevation_deg, "max_elevation_deg", max_elevation_deg);
  c.NonNegative("gust_std_mps", gust_std_mps);
  c.Positive("gust_time_constant_s", gust_time_constant_s);
  c.NonNegative("length_noise_std_m", length_noise_std_m);
  c.InRange("direction_noise_std_deg", direction_noise_std_deg, 0.0, 45.0);
  c.NonNegative("localisation_drift_std_m", localisation_drift_std_m);
  c.Positive("localisation_drift_time_constant_s", localisation_drift_time_constant_s);
  c.InRange("catenary_sag_deg_per_m", catenary_sag_deg_per_m, 0.0, 10.0);
  c.InRange("catenary_residual_fraction", catenary_residual_fraction, 0.0, 1.0);
  c.NonNegative("sensor_fault_time_s", sensor_fault_time_s);
  if (!c.message().empty() || model != PlantModel::kDynamic) return c.message();
  std::string why = dynamic.Validate();
  if (!why.empty()) return why;
  // The explicit lags need at least two physics steps per time constant.
  const double dt = 1.0 / physics_rate_hz;
  c.InRange("attitude_time_constant_s", dynamic.attitude_time_constant_s, 2.0 * dt, 5.0);
  c.InRange("motor_time_constant_s", dynamic.motor_time_constant_s, 2.0 * dt, 5.0);
  // The thrust must lift the airframe against the reel's pull and the tether's weight at full length.
  constexpr double kG = 9.80665;
  const double needed = (dynamic.mass_kg * kG + dynamic.reel_tension_n +
                         0.5 * dynamic.tether_mass_kg_per_m * kG * max_length_m) /
                        (dynamic.mass_kg * kG);
  if (c.message().empty() && !(dynamic.thrust_to_weight > 1.05 * needed)) {
    std::ostringstream os;
    os << "thrust_to_weight = " << dynamic.thrust_to_weight << " must be > " << 1.05 * needed
       << " to lift mass_kg = " << dynamic.mass_kg << " against reel_tension_n = " << dynamic.reel_tension_n
       << " and the tether's weight at max_length_m = " << max_length_m << " (5 % margin)";
    return os.str();
  }
  return c.message();
}

bool PlantParams::IsValid(std::string* why) const {
  std::string message = Validate();
  if (why) *why = message;
  return message.empty();
}

}  // namespace tetherplan::model
