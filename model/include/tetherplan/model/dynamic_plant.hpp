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

#include <vector>

#include "tetherplan/model/ou_process.hpp"
#include "tetherplan/model/plant.hpp"
#include "tetherplan/model/tether_chain.hpp"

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
  // The last segment's, about the virtual reel (the reel itself without contacts).
  TetherState Tether() const override { return ToTether(position_ - reel_).state; }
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

  // Contact flights (issue 22; docs/model.md, "The tether round an edge"): the edges the tether
  // wraps round as the airframe moves (model::WrappedTether, followed every physics step), and the
  // tether's friction coefficient at an edge (>= 0).  The tether then runs taut from the drum
  // round its contacts, and hangs, heavy, only beyond the last of them (the virtual reel): the
  // catenary, its tension and half its weight are the last segment's, the chord is the last
  // segment, and the taut constraint holds the whole chain's length (wrapped + chord) within the
  // paid-out length.  Friction: the tension changes across the contacts by the capstan factor
  // e^(mu * total turn), against the way the tether slides over them (the drum feels less of the
  // airframe's pull while paying out, more while winding in; smoothed over 1 cm/s of drum speed);
  // 0, the default, passes it unchanged.  Without edges the plant is bit for bit the one without.
  void SetContactEdges(std::vector<ContactEdge> edges, double edge_friction = 0.0);
  // Starts at `uav` wrapped round `wrapped` (indices into the edges, reel side first), trimmed as
  // Reset does about the virtual reel.
  void ResetWrapped(const Vec3& uav, const std::vector<int>& wrapped, std::uint64_t seed);
  // The frame of the commands and of the localiser's corrections: the virtual reel the executor
  // believes the last segment is about and the length it believes wrapped up to it (what the
  // onboard flight controller is told with each command; the origin and 0 without contacts).
  void CommandFrame(const Vec3& reel, double wrapped_m) {
    frame_reel_ = reel;
    frame_wrapped_m_ = wrapped_m;
  }
  bool has_contacts() const { return contacts_; }
  const WrappedTether& tether_chain() const { return tether_; }
  const Vec3& virtual_reel() const { return reel_; }
  double wrapped_length_m() const { return wrapped_m_; }

  // Stops every controller: the thrust vector and the reel motor's pull stay as they are.  With
  // drag, gusts and the tether's weight off, what is left is conservative; the tests measure the
  // integrator's energy drift this way.
  void Freeze() { frozen_ = true; }

 private:
  void SlowUpdate();
  // Reset's work about the virtual reel reel_ with wrapped_m_ wrapped up to it.
  void ResetAbout(const TetherState& start, std::uint64_t seed);
  // After a move: the chain followed, its virtual reel, wrapped length and total turn.
  void FollowContacts();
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
  TetherBasis Seen() const;
  // ChordLength() and Seen() of this physics step, computed once: the executor's reading and the
  // flight controller's at the slow tick that follows it see the same state.
  struct Sighting {
    std::int64_t step = -1;  // the step_count_ they are for (-1: none)
    double chord_length = 0.0;
    TetherBasis seen = Basis(TetherTrig{});  // of the state 0 until the first sighting
  };
  const Sighting& Sighted();
  Sighting sighting_;

  PlantParams params_;
  double dt_ = 1e-3;
  // The flight controller, gusts and drift run at physics_rate_hz / kSlowDivider.
  static constexpr int kSlowDivider = 10;
  double slow_dt_ = 1e-2;
  double drag_coefficient_ = 0.0;  // 0.5 rho C_d A
  double tan_tilt_ = 0.0;          // of the tilt limit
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

  // Contact flights: the tether round the edges, its virtual reel, the length wrapped up to it, its
  // total turn over the contacts, the edges' friction; the executor's frame (CommandFrame).
  bool contacts_ = false;
  WrappedTether tether_;
  Vec3 reel_ = Vec3::Zero();
  double wrapped_m_ = 0.0, turn_rad_ = 0.0, friction_ = 0.0;
  Vec3 frame_reel_ = Vec3::Zero();
  double frame_wrapped_m_ = 0.0;

  OuProcess3 gust_;
  double time_s_ = 0.0;
  std::int64_t step_count_ = 0;
  Rng wind_rng_, imu_rng_;
  TetherSensor sensor_;
};

}  // namespace tetherplan::model
