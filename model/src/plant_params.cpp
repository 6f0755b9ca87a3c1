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
  return c.message();
}

bool PlantParams::IsValid(std::string* why) const {
  std::string message = Validate();
  if (why) *why = message;
  return message.empty();
}

}  // namespace tetherplan::model
