// The dynamic plant: a multirotor flown by its own onboard flight controller on a tether from a
// tension-controlled reel (docs/model.md, "The dynamic plant").
//
// - The airframe is a point mass under gravity, quadratic drag against the air (mean wind plus
//   the Ornstein-Uhlenbeck gusts), the tether, and a thrust vector whose direction follows the
//   commanded attitude through a lag and a tilt limit and whose magnitude follows its command
//   through the motors' lag, bounded by the thrust-to-weight ratio.
// - The tether is inextensible and heavy.  Paid out longer than the chord it hangs in a shallow
//   catenary whose tension T = w d^(3/2) cos(theta) / sqrt(24 excess) pulls the airframe and the
//   drum along the chord; as the excess shrinks the catenary stiffens, and below the excess an
//   explicit step resolves it counts as taut: a velocity constraint then keeps the chord from
//   growing.  Half its weight loads the airframe, and the direction the angle sensor reads is the
//   tangent at the airframe; the localiser corrects the tangent and the encoder's length with the
//   tension it expects (the reel's setpoint), not the one there is.
// - The reel is a drum in torque mode: its motor pulls in with the tension setpoint, so it pays
//   out when the UAV pulls harder and winds in when less, its speed and acceleration bounded and
//   stopped at the length limits.  When the UAV closes faster than the drum can wind, the tether
//   goes slack: only the catenary's small tension is left, the encoder reads more than the chord
//   and the hanging tether meets the airframe steeply, so the localiser places the UAV too far out
//   and too high; the drum winds the slack in and the tether comes taut again.
// - The flight controller receives (L-dot, theta-dot, phi-dot) exactly as the kinematic plant
//   does and turns them, at 100 Hz, into thrust and attitude: the commanded velocity by Eq. 6
//   from its own estimate of the tether state (a complementary filter of the tether reading and
//   the accelerometer), a PI velocity loop, gravity and the measured tension compensated; it
//   never closes on the reel faster than 80 % of the reel's top speed, and, while the tension it
//   measures is under half the setpoint (the drum has fallen behind), more slowly still, not at
//   all at a quarter: its slack guard.  Near
//   the vertical nothing is special-cased: the azimuth of its estimate is as noisy there as the
//   sensing makes it, and the commands it receives are what the primitives make of Eq. 10.
//
// Integrated by semi-implicit Euler at physics_rate_hz; the taut tether is a velocity-level
// constraint solved between the airframe and the drum every step, followed by a projection that
// keeps the chord within the taut length.  Step() allocates nothing.
#pragma once

#include <cstdint>

#include "tetherplan/model/ou_process.hpp"
#include "tetherplan/model/plant.hpp"

namespace tetherplan::model {

inline constexpr double kGravity = 9.80665;     // m/s^2
inline constexpr double kAirDensity = 1.225;    // kg/m^3, sea level

class DynamicPlant final : public Plant {
 public:
  // Throws tetherplan::Error(kMalformedInput) if `params` is invalid.
  explicit DynamicPlant(const PlantParams& params);

  // Starts in trimmed hover at `start` (length clamped into the reel's limits, elevation into
  // [0, 90] deg): taut at the reel's tension, thrust balancing weight and tension.
  void Reset(const TetherState& start, std::uint64_t seed) override;
  void Command(const TetherState& rates) override;
  void Step() override;
  SensorReading Sense() override;

  Vec3 Position() const override { return position_; }
  TetherState Tether() const override { return ToTether(position_).state; }
  double time_s() const override { return time_s_; }
  double dt_s() const override { return dt_; }
  const PlantParams& params() const override { return params_; }

  // Ground truth of the physics, for tests and benchmarks.
  const Vec3& velocity_mps() const { return velocity_; }
  const Vec3& thrust_n() const { return thrust_; }
  double reel_length_m() const { return reel_length_; }   // paid out
  double reel_speed_mps() const { return reel_speed_; }   // > 0 paying out
  double tension_n() const { return tension_; }           // the catenary's alone when not taut
  // Slack: the tether no longer holds the airframe (its tension under a tenth of the reel's pull).
  bool slack() const { return tension_ < 0.1 * params_.dynamic.reel_tension_n; }
  Vec3 air_velocity_mps() const { return mean_wind_ + gust_.value(); }
  const Vec3& estimated_position_m() const { return est_position_; }
  const Vec3& estimated_velocity_mps() const { return est_velocity_; }

  // Stops every controller: the thrust vector and the reel motor's pull stay as they are.  With
  // drag, gusts and the tether's weight off, what is left is conservative; the tests measure the
  // integrator's energy drift this way.
  void Freeze() { frozen_ = true; }

 private:
  void SlowUpdate();
  // The catenary's excess length below which the tether counts as taut, for a factor `a`.
  double StiffLimit(double a) const;
  // An upper bound of StiffLimit(a) from the last exact one (remembered in stiff_cache_), or
  // infinity: the step computes the limit (a cube root) only where the bound cannot decide.
  double StiffLimitBound(double a) const;
  double CachedStiffLimit(double a);
  // The localiser's chord length from the encoder.
  double ChordLength() const;
  void FlightController();
  // The tether's direction at the airframe as the localiser has corrected it.
  TetherState Seen() const;
  // ChordLength() and Seen() of this physics step, computed once: the executor's reading and the
  // flight controller's at the slow tick that follows it see the same state.
  struct Sighting {
    std::int64_t step = -1;  // the step_count_ they are for (-1: none)
    double chord_length = 0.0;
    TetherState seen;
  };
  const Sighting& Sighted();
  Sighting sighting_;

  PlantParams params_;
  double dt_ = 1e-3;
  // The flight controller, gusts and drift run at physics_rate_hz / kSlowDivider.
  static constexpr int kSlowDivider = 10;
  double slow_dt_ = 1e-2;
  double drag_coefficient_ = 0.0;  // 0.5 rho C_d A
  double max_catenary_stiffness_ = 0.0;
  struct StepConstants {  // the physics step's divisors, inverted once (the constructor)
    double inverse_dt = 1e3, attitude_gain = 0.0, motor_gain = 0.0, dt_over_mass = 0.0, dt_over_drum = 0.0;
    double inverse_mass = 0.0, inverse_drum = 0.0, effective_mass = 0.0, stiff_scale = 0.0;
  } step_;
  Vec3 mean_wind_ = Vec3::Zero();
  // The last exact StiffLimit: its factor and value (a = 0: none yet).  Only speed depends on it,
  // never a result: the bound only ever spares computing a limit that would not be used.
  struct {
    double a = 0.0, limit = 0.0;
  } stiff_cache_;

  // Airframe, actuators, reel.
  Vec3 position_ = Vec3::Zero(), velocity_ = Vec3::Zero();
  Vec3 thrust_dir_ = Vec3::UnitY(), thrust_dir_cmd_ = Vec3::UnitY();
  double thrust_mag_ = 0.0, thrust_mag_cmd_ = 0.0;
  Vec3 thrust_ = Vec3::Zero();
  double reel_length_ = 0.0, reel_speed_ = 0.0, tension_ = 0.0;

  // The flight controller's estimate and loop state.
  TetherState command_;
  Vec3 est_position_ = Vec3::Zero(), est_velocity_ = Vec3::Zero();
  Vec3 velocity_integral_ = Vec3::Zero();
  Vec3 velocity_at_last_tick_ = Vec3::Zero();
  bool frozen_ = false;

  OuProcess3 gust_;
  double time_s_ = 0.0;
  std::int64_t step_count_ = 0;
  Rng wind_rng_, imu_rng_;
  TetherSensor sensor_;
};

}  // namespace tetherplan::model
