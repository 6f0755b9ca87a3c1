#include "tetherplan/model/tether_sensor.hpp"

#include <limits>

namespace tetherplan::model {

void TetherSensor::Configure(const PlantParams& p, double drift_dt) {
  fault_ = p.sensor_fault;
  fault_time_s_ = p.sensor_fault_time_s;
  direction_sigma_rad_ = p.direction_noise_std_deg * kDegToRad;
  length_sigma_m_ = p.length_noise_std_m;
  drift_.Configure(p.localisation_drift_std_m, p.localisation_drift_time_constant_s, drift_dt);
}

void TetherSensor::Reset(std::uint64_t seed, const TetherState& truth) {
  drift_rng_.Seed(DeriveSeed(seed, 2));
  noise_rng_.Seed(DeriveSeed(seed, 3));
  drift_.Start(drift_rng_);
  last_good_ = SensorReading{0.0, truth, ToCartesian(truth)};
  last_good_angles_ = true;
}

Vec3 TetherSensor::ReadBelieved(double time_s, double length_m, const TetherBasis& b) {
  if (fault_ != SensorFault::kNone && time_s >= fault_time_s_) {
    // A frozen sensor still arrives on time; only its values stop changing.
    if (fault_ == SensorFault::kFrozen) return last_good_.believed;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return Vec3(nan, nan, nan);
  }
  // The tether direction with isotropic angular noise: a tangential perturbation of the unit
  // vector, so the azimuth's error grows like 1/cos(theta) and vanishes into noise at the apex.
  const double n1 = noise_rng_.StandardNormal(), n2 = noise_rng_.StandardNormal();
  const Vec3 direction = (b.radial + direction_sigma_rad_ * (n1 * b.elevation + n2 * b.azimuth)).normalized();
  const double length = length_m + length_sigma_m_ * noise_rng_.StandardNormal();
  // The localiser's residual error is a slowly drifting offset of the believed position.
  const Vec3 believed = length * direction + drift_.value();
  last_good_.time_s = time_s;
  last_good_.believed = believed;
  last_good_angles_ = false;
  return believed;
}

SensorReading TetherSensor::Read(double time_s, double length_m, const TetherBasis& b) {
  const Vec3 believed = ReadBelieved(time_s, length_m, b);
  if (fault_ == SensorFault::kNonFinite && time_s >= fault_time_s_) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return SensorReading{time_s, TetherState{nan, nan, nan}, believed};
  }
  // The angles of the last good reading, when a reading without them (ReadBelieved) left them
  // out: the same function of the same position, so the same bits as if taken then.
  if (!last_good_angles_) {
    last_good_.tether = ToTether(last_good_.believed).state;
    last_good_angles_ = true;
  }
  return SensorReading{time_s, last_good_.tether, last_good_.believed};
}

}  // namespace tetherplan::model
