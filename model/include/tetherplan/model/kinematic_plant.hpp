// The kinematic plant: a Fotokite-style airframe stabilised on a taut tether (Lupashin &
// D'Andrea 2013, the paper's platform) whose tether coordinates each follow their commanded rate
// through a first-order lag under rate and acceleration limits, with hard stops at the length
// limits, the ground and short of the vertical (docs/model.md).
#pragma once

#include <cstdint>

#include "tetherplan/model/ou_process.hpp"
#include "tetherplan/model/plant.hpp"

namespace tetherplan::model {

class KinematicPlant final : public Plant {
 public:
  // Throws tetherplan::Error(kMalformedInput) if `params` is invalid.
  explicit KinematicPlant(const PlantParams& params);

  void Reset(const TetherState& start, std::uint64_t seed) override;
  void Command(const TetherState& rates) override;
  void Step() override;
  SensorReading Sense() override;

  Vec3 Position() const override { return ToCartesian(state_); }
  TetherState Tether() const override { return state_; }
  double time_s() const override { return time_s_; }
  double dt_s() const override { return dt_; }
  const PlantParams& params() const override { return params_; }

  const TetherState& state() const { return state_; }
  const TetherState& rates() const { return rates_; }
  const Vec3& gust_mps() const { return gust_.value(); }
  const Vec3& localisation_drift_m() const { return sensor_.drift_m(); }

 private:
  void UpdateSlowProcesses();

  PlantParams params_;
  double dt_ = 1e-3;
  double inverse_reel_time_constant_ = 1.0, inverse_airframe_time_constant_ = 1.0;
  // Wind and drift evolve at this slower fixed rate; both have time constants of seconds.
  static constexpr int kSlowDivider = 10;
  double min_elev_ = 0.0, max_elev_ = 0.0;

  TetherState state_;
  TetherState rates_;
  TetherState command_;
  TetherState gust_rates_;  // the gust projected onto the tether axes, held between slow updates
  OuProcess3 gust_;
  double time_s_ = 0.0;
  std::int64_t step_count_ = 0;
  Rng wind_rng_;
  TetherSensor sensor_;
};

}  // namespace tetherplan::model
