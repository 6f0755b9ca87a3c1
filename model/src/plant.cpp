#include "tetherplan/model/plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tetherplan/model/error.hpp"

namespace tetherplan::model {

namespace {

// One axis: a first-order lag towards the commanded rate, the acceleration bounded, the rate
// bounded.  Returns the new rate.
inline double LagAxis(double rate, double target, double time_constant, double max_accel, double max_rate, double dt) {
  const double accel = std::clamp((target - rate) / time_constant, -max_accel, max_accel);
  return std::clamp(rate + accel * dt, -max_rate, max_rate);
}

inline double FiniteOrZero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

Plant::Plant(const PlantParams& params) : params_(params) {
  const std::string why = params.Validate();
  if (!why.empty()) throw Error(ErrorKind::kMalformedInput, "plant: " + why);
  dt_ = 1.0 / params_.physics_rate_hz;
  const double slow_dt = dt_ * kSlowDivider;
  // Exact discretisation of an Ornstein-Uhlenbeck process with stationary std sigma:
  // x' = a x + sigma sqrt(1 - a^2) n, a = exp(-dt / tau).
  slow_decay_gust_ = std::exp(-slow_dt / params_.gust_time_constant_s);
  slow_kick_gust_ = params_.gust_std_mps * std::sqrt(1.0 - slow_decay_gust_ * slow_decay_gust_);
  slow_decay_drift_ = std::exp(-slow_dt / params_.localisation_drift_time_constant_s);
  slow_kick_drift_ = params_.localisation_drift_std_m * std::sqrt(1.0 - slow_decay_drift_ * slow_decay_drift_);
  min_elev_ = params_.min_elevation_deg * kDegToRad;
  max_elev_ = params_.max_elevation_deg * kDegToRad;
  Reset(TetherState{params_.min_length_m, min_elev_, 0.0}, 0);
}

void Plant::Reset(const TetherState& start, std::uint64_t seed) {
  state_.length = std::clamp(FiniteOrZero(start.length), params_.min_length_m, params_.max_length_m);
  state_.elevation = std::clamp(FiniteOrZero(start.elevation), min_elev_, max_elev_);
  state_.azimuth = WrapAngle(FiniteOrZero(start.azimuth));
  rates_ = TetherState{};
  command_ = TetherState{};
  time_s_ = 0.0;
  step_count_ = 0;
  wind_rng_.Seed(DeriveSeed(seed, 1));
  drift_rng_.Seed(DeriveSeed(seed, 2));
  sensor_rng_.Seed(DeriveSeed(seed, 3));
  for (int i = 0; i < 3; ++i) {
    gust_[i] = params_.gust_std_mps * wind_rng_.StandardNormal();
    drift_[i] = params_.localisation_drift_std_m * drift_rng_.StandardNormal();
  }
  UpdateSlowProcesses();
  last_good_reading_ = SensorReading{0.0, state_};
}

void Plant::Command(const TetherState& rates) {
  command_.length = FiniteOrZero(rates.length);
  command_.elevation = FiniteOrZero(rates.elevation);
  command_.azimuth = FiniteOrZero(rates.azimuth);
}

void Plant::UpdateSlowProcesses() {
  // Gust and drift advance one slow step; the gust is projected onto the tether axes and held
  // until the next slow step (the gusts' time constant is seconds, the hold 10 ms).
  if (step_count_ > 0) {
    for (int i = 0; i < 3; ++i) {
      gust_[i] = slow_decay_gust_ * gust_[i] + slow_kick_gust_ * wind_rng_.StandardNormal();
      drift_[i] = slow_decay_drift_ * drift_[i] + slow_kick_drift_ * drift_rng_.StandardNormal();
    }
  }
  const TetherBasis b = Basis(state_);
  const double l = state_.length;
  const double horizontal = l * std::cos(state_.elevation);  // > 0: elevation stops short of 90
  gust_rates_.length = gust_.dot(b.radial);
  gust_rates_.elevation = gust_.dot(b.elevation) / l;
  gust_rates_.azimuth = gust_.dot(b.azimuth) / horizontal;
}

void Plant::Step() {
  if (step_count_ % kSlowDivider == 0) UpdateSlowProcesses();
  const PlantParams& p = params_;
  // The gust adds to what each axis' loop is driven towards; the loops' limits still hold.
  rates_.length = LagAxis(rates_.length, command_.length + gust_rates_.length, p.reel_time_constant_s,
                          p.max_length_accel_mps2, p.max_length_rate_mps, dt_);
  rates_.elevation = LagAxis(rates_.elevation, command_.elevation + gust_rates_.elevation, p.airframe_time_constant_s,
                             p.max_angular_accel_radps2, p.max_elevation_rate_radps, dt_);
  rates_.azimuth = LagAxis(rates_.azimuth, command_.azimuth + gust_rates_.azimuth, p.airframe_time_constant_s,
                           p.max_angular_accel_radps2, p.max_azimuth_rate_radps, dt_);

  state_.length += rates_.length * dt_;
  state_.elevation += rates_.elevation * dt_;
  state_.azimuth = WrapAngle(state_.azimuth + rates_.azimuth * dt_);

  // Hard stops: the reel saturates at its limits, the airframe cannot pass its elevation limit
  // nor the ground.  Motion into a stop is absorbed.
  if (state_.length > p.max_length_m) {
    state_.length = p.max_length_m;
    rates_.length = std::min(rates_.length, 0.0);
  } else if (state_.length < p.min_length_m) {
    state_.length = p.min_length_m;
    rates_.length = std::max(rates_.length, 0.0);
  }
  if (state_.elevation > max_elev_) {
    state_.elevation = max_elev_;
    rates_.elevation = std::min(rates_.elevation, 0.0);
  } else if (state_.elevation < min_elev_) {
    state_.elevation = min_elev_;
    rates_.elevation = std::max(rates_.elevation, 0.0);
  }
  ++step_count_;
  time_s_ = static_cast<double>(step_count_) * dt_;
}

void Plant::AdvanceTo(double t_s) {
  // Half a step of slack so that accumulated rounding never adds an extra step.
  while (time_s_ + 0.5 * dt_ < t_s) Step();
}

SensorReading Plant::Sense() {
  const PlantParams& p = params_;
  if (p.sensor_fault != SensorFault::kNone && time_s_ >= p.sensor_fault_time_s) {
    // A frozen sensor still arrives on time; only its values stop changing.
    if (p.sensor_fault == SensorFault::kFrozen) return SensorReading{time_s_, last_good_reading_.tether};
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return SensorReading{time_s_, TetherState{nan, nan, nan}};
  }
  // The tether direction with isotropic angular noise: a tangential perturbation of the unit
  // vector, so the azimuth's error grows like 1/cos(theta) and vanishes into noise at the apex.
  TetherState seen = state_;
  seen.elevation -= p.catenary_sag_deg_per_m * kDegToRad * state_.length * p.catenary_residual_fraction;
  const TetherBasis b = Basis(seen);
  const double sigma = p.direction_noise_std_deg * kDegToRad;
  const double n1 = sensor_rng_.StandardNormal(), n2 = sensor_rng_.StandardNormal();
  const Vec3 direction = (b.radial + sigma * (n1 * b.elevation + n2 * b.azimuth)).normalized();
  const double length = state_.length + p.length_noise_std_m * sensor_rng_.StandardNormal();
  // The localiser's residual error is a slowly drifting offset of the believed position.
  const Vec3 believed = length * direction + drift_;
  SensorReading reading{time_s_, ToTether(believed).state};
  last_good_reading_ = reading;
  return reading;
}

}  // namespace tetherplan::model
