// The simulated tethered UAV (the paper's platform: a Fotokite-style airframe stabilised on a
// taut tether, Lupashin & D'Andrea 2013).  It takes commanded rates u = (L-dot, theta-dot,
// phi-dot) and knows nothing of waypoints or controllers: what the paper observes must emerge
// from these physics.  Step() allocates nothing.
#pragma once

#include <cstdint>

#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/random.hpp"

namespace tetherplan::model {

// What the UAV's own sensing reports: the localiser's tether length, elevation and azimuth.
struct SensorReading {
  double time_s = 0.0;
  TetherState tether;  // may be non-finite under an injected fault
};

class Plant {
 public:
  // Throws tetherplan::Error(kMalformedInput) if `params` is invalid.
  explicit Plant(const PlantParams& params);

  // Starts a trial at rest at `start` (clamped into the plant's limits), seeding every random
  // stream from `seed`.  Wind and localisation drift start in their stationary distributions.
  void Reset(const TetherState& start, std::uint64_t seed);

  // Holds the commanded rates until the next call.  Non-finite components count as zero.
  void Command(const TetherState& rates);

  // Advances the physics by one fixed step (1 / physics_rate_hz).
  void Step();
  // Steps until time >= t_s.
  void AdvanceTo(double t_s);

  // The localiser's reading now (draws sensor noise).
  SensorReading Sense();

  // Ground truth.
  double time_s() const { return time_s_; }
  const TetherState& state() const { return state_; }
  const TetherState& rates() const { return rates_; }
  Vec3 Position() const { return ToCartesian(state_); }
  const Vec3& gust_mps() const { return gust_; }
  const Vec3& localisation_drift_m() const { return drift_; }
  const PlantParams& params() const { return params_; }
  double dt_s() const { return dt_; }

 private:
  void UpdateSlowProcesses();

  PlantParams params_;
  double dt_ = 1e-3;
  // Wind and drift evolve at this slower fixed rate; both have time constants of seconds.
  static constexpr int kSlowDivider = 10;
  double slow_decay_gust_ = 0.0, slow_kick_gust_ = 0.0;
  double slow_decay_drift_ = 0.0, slow_kick_drift_ = 0.0;
  double min_elev_ = 0.0, max_elev_ = 0.0;

  TetherState state_;
  TetherState rates_;
  TetherState command_;
  TetherState gust_rates_;  // the gust projected onto the tether axes, held between slow updates
  Vec3 gust_ = Vec3::Zero();
  Vec3 drift_ = Vec3::Zero();
  double time_s_ = 0.0;
  std::int64_t step_count_ = 0;
  Rng wind_rng_, drift_rng_, sensor_rng_;
  SensorReading last_good_reading_;
};

}  // namespace tetherplan::model
