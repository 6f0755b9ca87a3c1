#include "tetherplan/model/dynamic_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tetherplan/model/error.hpp"

namespace tetherplan::model {

namespace {

inline double FiniteOrZero(double v) { return std::isfinite(v) ? v : 0.0; }

// The complementary filter's damping ratio (position from the tether, acceleration from the IMU).
constexpr double kObserverDamping = 0.7;
// The flight controller trusts the tension it measures up to this multiple of the reel's
// setpoint: beyond it something other than the reel holds the tether (its end stop, its speed
// limit), and compensating more would pull against that hold without bound.
constexpr double kTensionTrustFactor = 2.0;
// The velocity integrator's authority, as a fraction of g (anti-windup).
constexpr double kIntegralAuthority = 0.3;
// The thrust never drops below this fraction of the weight (the motors keep spinning).
constexpr double kMinThrustFraction = 0.05;
// The flight controller never closes on the reel faster than this fraction of the reel's top
// wind-in speed: the margin that the velocity loop's overshoot (6 % on a step) and the apparent
// velocity of the localisation drift (about 0.05 m/s) need for the drum to keep the tether taut.
// Without it a reel slower than the commands (a plant 30 % off) let a 27 m tether go slack, sag,
// and mislead the localiser by metres (found by bench --suite safety; docs/model.md, "Slack").
constexpr double kReelMargin = 0.8;
// The slack guard: below this fraction of the reel's setpoint, the measured tension says the drum
// has fallen behind the airframe, and the closing limit shrinks linearly to nothing at the second
// fraction: closing further would only add slack, and a sagging tether meets the airframe steeply
// enough to put the localiser's height metres high (docs/model.md, "Slack").  Found by bench
// --suite safety in the dynamic plant: 1 m up in a plant 30 % off, the localiser read the airframe
// 0.9 m above where it was, and the flight controller brought it down to the ground.
constexpr double kSlackGuardStart = 0.5;
constexpr double kSlackGuardStop = 0.25;
// Contact flights with edge friction: the drum speed (m/s) over which the capstan factor turns
// from holding (e^(+mu turn), winding in) to yielding (e^(-mu turn), paying out) — a tanh, so that
// the drum at rest is neither.
constexpr double kFrictionSpeed = 0.01;

// A heavy tether between two points a chord `d` apart, `excess` longer than the chord, hangs in a
// catenary whose tension along the chord is, for a shallow cable, T = w d^(3/2) cos(theta) /
// sqrt(24 excess): returns the factor A = w d^(3/2) cos(theta) / sqrt(24), so that T = A / sqrt(excess).
inline double CatenaryFactor(double weight_per_m, const Vec3& p, double d) {
  // d cos(theta); positions are metres to a few hundred, so x^2 + z^2 neither overflows nor
  // underflows to a wrong value (hypot's scaling is not needed at the physics rate).
  const double horizontal = std::sqrt(p.x() * p.x() + p.z() * p.z());
  return weight_per_m * std::sqrt(d) * horizontal / std::sqrt(24.0);
}

}  // namespace

inline double DynamicPlant::StiffLimitBound(double a) const {
  // The limit is (a / (2 k_max))^(2/3): for a >= a0, limit(a) <= limit(a0) a / a0, and for a <= a0,
  // limit(a) <= limit(a0).  The factor 1 + 1e-12 covers the few ulps by which cbrt and the products
  // may round either way.
  if (!(stiff_cache_.a > 0.0)) return std::numeric_limits<double>::infinity();
  const double ratio = std::max(a / stiff_cache_.a, 1.0);
  return stiff_cache_.limit * ratio * (1.0 + 1e-12);
}

DynamicPlant::DynamicPlant(const PlantParams& params) : params_(params) {
  params_.model = PlantModel::kDynamic;
  const std::string why = params_.Validate();
  if (!why.empty()) throw Error(ErrorKind::kMalformedInput, "plant: " + why);
  dt_ = 1.0 / params_.physics_rate_hz;
  slow_dt_ = dt_ * kSlowDivider;
  const DynamicParams& d = params_.dynamic;
  drag_coefficient_ = 0.5 * kAirDensity * d.drag_area_m2;
  tan_tilt_ = std::tan(d.max_tilt_deg * kDegToRad);
  // The stiffest catenary an explicit step resolves: k dt^2 / m_eff = 0.05 (m_eff of the airframe
  // and the drum in series).
  const double m_eff = 1.0 / (1.0 / d.mass_kg + 1.0 / d.reel_drum_mass_kg);
  max_catenary_stiffness_ = 0.05 * m_eff / (dt_ * dt_);
  // What the physics step divides by, divided once: the step is the hot loop of every flight.
  step_.inverse_dt = 1.0 / dt_;
  step_.attitude_gain = dt_ / d.attitude_time_constant_s;
  step_.motor_gain = dt_ / d.motor_time_constant_s;
  step_.dt_over_mass = dt_ / d.mass_kg;
  step_.dt_over_drum = dt_ / d.reel_drum_mass_kg;
  step_.inverse_mass = 1.0 / d.mass_kg;
  step_.inverse_drum = 1.0 / d.reel_drum_mass_kg;
  step_.effective_mass = 1.0 / (step_.inverse_mass + step_.inverse_drum);
  step_.stiff_scale = 1.0 / (2.0 * max_catenary_stiffness_);
  mean_wind_ = Vec3(d.mean_wind_east_mps, 0.0, d.mean_wind_north_mps);
  gust_.Configure(params_.gust_std_mps, params_.gust_time_constant_s, slow_dt_);
  sensor_.Configure(params_, slow_dt_);
  Reset(TetherState{std::max(params_.min_length_m, 2.0), 0.5, 0.0}, 0);
}

void DynamicPlant::SetContactEdges(std::vector<ContactEdge> edges, double edge_friction) {
  contacts_ = !edges.empty();
  tether_ = WrappedTether(std::move(edges));
  friction_ = std::isfinite(edge_friction) ? std::max(0.0, edge_friction) : 0.0;
}

void DynamicPlant::Reset(const TetherState& start, std::uint64_t seed) {
  reel_ = Vec3::Zero();
  wrapped_m_ = 0.0;
  turn_rad_ = 0.0;
  TetherState q;
  q.length = std::clamp(FiniteOrZero(start.length), params_.min_length_m, params_.max_length_m);
  q.elevation = std::clamp(FiniteOrZero(start.elevation), 0.0, 0.5 * kPi);
  q.azimuth = WrapAngle(FiniteOrZero(start.azimuth));
  ResetAbout(q, seed);
  if (contacts_) tether_.Reset(position_);
}

void DynamicPlant::ResetWrapped(const Vec3& uav, const std::vector<int>& wrapped, std::uint64_t seed) {
  if (!contacts_ || wrapped.empty()) {
    Reset(ToTether(uav).state, seed);
    return;
  }
  tether_.ResetWrapped(uav, wrapped);
  reel_ = tether_.chain().VirtualReel();
  const TetherState q = ToTether(uav - reel_).state;
  wrapped_m_ = tether_.chain().length_m - q.length;
  ResetAbout(q, seed);
  FollowContacts();
}

void DynamicPlant::ResetAbout(const TetherState& q, std::uint64_t seed) {
  const DynamicParams& d = params_.dynamic;
  position_ = reel_ + ToCartesian(q);
  velocity_ = Vec3::Zero();
  // At rest the tether hangs with the excess length at which its catenary holds the reel's pull,
  // or taut at the stiff limit if that is shorter (a short or steep tether).
  const double a = CatenaryFactor(d.tether_mass_kg_per_m * kGravity, position_ - reel_, q.length);
  const double rest_excess = std::max(StiffLimit(a), (a / d.reel_tension_n) * (a / d.reel_tension_n));
  reel_length_ = std::clamp(wrapped_m_ + q.length + rest_excess, params_.min_length_m, params_.max_length_m);
  // Near the end of the tether the airframe starts where the catenary still reaches.
  const double free = reel_length_ - wrapped_m_;
  if (q.length > free - rest_excess)
    position_ = reel_ + (position_ - reel_) * (std::max(free - rest_excess, 1e-3) / q.length);
  frame_reel_ = reel_;
  frame_wrapped_m_ = wrapped_m_;
  reel_speed_ = 0.0;
  tension_ = d.reel_tension_n;
  stiff_cache_ = {};
  sighting_ = {};
  command_ = TetherState{};
  frozen_ = false;
  time_s_ = 0.0;
  step_count_ = 0;
  wind_rng_.Seed(DeriveSeed(seed, 1));
  imu_rng_.Seed(DeriveSeed(seed, 4));
  gust_.Start(wind_rng_);
  sensor_.Reset(seed, q);

  // Trimmed hover: the thrust balances the weight, half the tether's weight and the reel's pull,
  // and the velocity integrator already holds the part of it the controller does not model (the
  // tether's weight).  The estimate has converged on what the localiser believes.
  const Vec3 e = (position_ - reel_).normalized();
  const double tether_load = 0.5 * d.tether_mass_kg_per_m * kGravity * (reel_length_ - wrapped_m_);
  const Vec3 hover = (d.mass_kg * kGravity + tether_load) * Vec3::UnitY() + d.reel_tension_n * e;
  thrust_ = hover;
  thrust_mag_ = thrust_mag_cmd_ = hover.norm();
  thrust_dir_ = thrust_dir_cmd_ = hover / thrust_mag_;
  velocity_integral_ = Vec3::Zero();
  if (d.velocity_integral_gain_per_s2 > 0.0)
    velocity_integral_.y() = tether_load / (d.mass_kg * d.velocity_integral_gain_per_s2);
  est_position_ = position_ + sensor_.drift_m();
  est_velocity_ = Vec3::Zero();
  velocity_at_last_tick_ = velocity_;
}

void DynamicPlant::Command(const TetherState& rates) {
  command_.length = FiniteOrZero(rates.length);
  command_.elevation = FiniteOrZero(rates.elevation);
  command_.azimuth = FiniteOrZero(rates.azimuth);
}

double DynamicPlant::StiffLimit(double a) const {
  // The catenary stiffens as the excess shrinks (dT/d excess = A / (2 excess^1.5)); below the
  // excess at which an explicit step would stop resolving it, the tether counts as taut: the
  // velocity constraint holds it there.  Weightless (a = 0): taut means exactly the paid-out length.
  const double s = a * step_.stiff_scale;  // a / (2 k_max)
  return a > 0.0 ? std::cbrt(s * s) : 0.0;
}

double DynamicPlant::CachedStiffLimit(double a) {
  const double limit = StiffLimit(a);
  if (a > 0.0) stiff_cache_ = {a, limit};
  return limit;
}

double DynamicPlant::ChordLength() const {
  // What the localiser makes of the encoder: the paid-out length less the catenary's excess at the
  // tension it expects (the reel's setpoint).
  // Contact flights: the sag is the last segment's, the length the whole chain's.
  const Vec3 rel = position_ - reel_;
  const double d = rel.norm();
  const double a = CatenaryFactor(params_.dynamic.tether_mass_kg_per_m * kGravity, rel, d);
  const double expected = a / params_.dynamic.reel_tension_n, sag = expected * expected;
  return reel_length_ - (sag >= StiffLimitBound(a) ? sag : std::max(StiffLimit(a), sag));
}

TetherBasis DynamicPlant::Seen() const {
  // Contact flights: the last segment's tangent, hanging from the virtual reel; the localiser
  // takes the length hanging there to be the paid-out length less what it believes wrapped.
  // The tangent of a shallow catenary's elevation at its upper end exceeds its chord's (y / h) by
  // w s / (2 T) (w the weight per metre, s the length, T the tension along the chord); the
  // localiser takes off the excess it expects at the reel's setpoint.  As the tension vanishes the
  // tangent hangs straight down from the airframe (90 deg), and the basis stays finite.
  double rise = 0.0;
  const double w = params_.dynamic.tether_mass_kg_per_m * kGravity;
  if (w > 0.0) {
    const double actual = w * (reel_length_ - wrapped_m_) / (2.0 * std::max(tension_, 1e-9));
    const double expected = w * (reel_length_ - frame_wrapped_m_) / (2.0 * params_.dynamic.reel_tension_n);
    rise = actual - expected;
  }
  return BasisRaised(position_ - reel_, rise);
}

const DynamicPlant::Sighting& DynamicPlant::Sighted() {
  if (sighting_.step != step_count_) sighting_ = {step_count_, ChordLength(), Seen()};
  return sighting_;
}

SensorReading DynamicPlant::Sense() {
  const Sighting& s = Sighted();
  return sensor_.Read(time_s_, s.chord_length, s.seen);
}

void DynamicPlant::SlowUpdate() {
  if (step_count_ > 0) {
    gust_.Advance(wind_rng_);
    sensor_.AdvanceDrift();
  }
  if (!frozen_) FlightController();
}

void DynamicPlant::FlightController() {
  const PlantParams& p = params_;
  const DynamicParams& d = p.dynamic;
  const double h = slow_dt_;

  // The estimate: predict with the accelerometer (the mean acceleration since the last tick,
  // its white noise averaged over the steps), correct with the FC's own tether reading.
  Vec3 accel = (velocity_ - velocity_at_last_tick_) / h;
  velocity_at_last_tick_ = velocity_;
  const double imu_sigma = d.accel_noise_std_mps2 / std::sqrt(static_cast<double>(kSlowDivider));
  for (int i = 0; i < 3; ++i) accel[i] += imu_sigma * imu_rng_.StandardNormal();
  est_position_ += est_velocity_ * h + 0.5 * accel * h * h;
  est_velocity_ += accel * h;
  const Sighting& sighted = Sighted();
  // The FC reads positions, never angles (ReadBelieved: the reading's believed position alone).
  const Vec3 believed = sensor_.ReadBelieved(time_s_, sighted.chord_length, sighted.seen);
  // The reading's length (Eq. 2's |p|): finite exactly when the whole reading is.
  const double length = believed.norm();
  if (std::isfinite(length)) {
    const double w = d.observer_bandwidth_radps;
    // About the frame it is told (contact flights): the reading's length less the length wrapped.
    const Vec3 about =
        frame_wrapped_m_ == 0.0 || !(length > 0.0) ? believed : Vec3(believed * ((length - frame_wrapped_m_) / length));
    const Vec3 innovation = frame_reel_ + about - est_position_;
    est_position_ += (2.0 * kObserverDamping * w * h) * innovation;
    est_velocity_ += (w * w * h) * innovation;
  }

  // The commanded velocity: Eq. 6 at the estimated tether state, the command within the FC's limits.
  // (Eq. 6 from the estimated position itself: JacobianAt, no angle.)
  const Vec3 from_reel = est_position_ - frame_reel_;
  const Mat3 j = JacobianAt(from_reel);
  const double l_rate = std::clamp(command_.length, -p.max_length_rate_mps, p.max_length_rate_mps);
  const double e_rate = std::clamp(command_.elevation, -p.max_elevation_rate_radps, p.max_elevation_rate_radps);
  const double a_rate = std::clamp(command_.azimuth, -p.max_azimuth_rate_radps, p.max_azimuth_rate_radps);
  Vec3 v_ref = l_rate * j.col(0) + e_rate * j.col(1) + a_rate * j.col(2);
  const double speed = v_ref.norm();
  if (speed > d.max_speed_mps) v_ref *= d.max_speed_mps / speed;
  // The estimated chord is Eq. 6's first column (from_reel / |from_reel|), where it is defined.
  const double l_est = from_reel.norm();
  const Vec3 chord = l_est > 1e-9 ? Vec3(j.col(0)) : Vec3::UnitY();
  // The tension the FC measures (the true one and the sensor's noise): the thrust compensates it,
  // and a tether that has lost most of it is going slack.
  const double measured = std::max(0.0, tension_ + d.tension_noise_std_n * imu_rng_.StandardNormal());
  double closing_max = kReelMargin * p.max_length_rate_mps;
  const double held = measured / d.reel_tension_n;
  if (held < kSlackGuardStart)  // above it the limit is, bit for bit, the one without the guard
    closing_max *= std::clamp((held - kSlackGuardStop) / (kSlackGuardStart - kSlackGuardStop), 0.0, 1.0);
  const double closing = -v_ref.dot(chord);
  if (closing > closing_max) v_ref += (closing - closing_max) * chord;

  // PI velocity loop -> the acceleration wanted.
  const Vec3 error = v_ref - est_velocity_;
  velocity_integral_ += error * h;
  if (d.velocity_integral_gain_per_s2 > 0.0) {
    const double cap = kIntegralAuthority * kGravity / d.velocity_integral_gain_per_s2;
    const double n = velocity_integral_.norm();
    if (n > cap) velocity_integral_ *= cap / n;
  }
  const Vec3 accel_wanted = d.velocity_gain_per_s * error + d.velocity_integral_gain_per_s2 * velocity_integral_;

  // Thrust: the acceleration, gravity and the measured tension (along the estimated chord).
  const double pull = std::min(measured, kTensionTrustFactor * d.reel_tension_n);
  Vec3 force = d.mass_kg * (accel_wanted + kGravity * Vec3::UnitY()) + pull * chord;

  // Limits, the vertical first: the thrust's magnitude within [min, max], its tilt within the limit.
  const double f_max = d.thrust_to_weight * d.mass_kg * kGravity;
  const double vertical = std::clamp(force.y(), kMinThrustFraction * d.mass_kg * kGravity, f_max);
  const double horizontal_max = std::min(vertical * tan_tilt_, std::sqrt(f_max * f_max - vertical * vertical));
  Vec3 horizontal(force.x(), 0.0, force.z());
  const double hn = horizontal.norm();
  if (hn > horizontal_max) horizontal *= horizontal_max / hn;
  force = horizontal + vertical * Vec3::UnitY();
  thrust_mag_cmd_ = force.norm();
  thrust_dir_cmd_ = force / thrust_mag_cmd_;
}

void DynamicPlant::Step() {
  if (step_count_ % kSlowDivider == 0) SlowUpdate();
  const PlantParams& p = params_;
  const DynamicParams& d = p.dynamic;

  // Actuators: the attitude (the thrust's direction) and the motors (its magnitude) lag.
  thrust_dir_ += (thrust_dir_cmd_ - thrust_dir_) * step_.attitude_gain;
  thrust_dir_.normalize();
  thrust_mag_ += (thrust_mag_cmd_ - thrust_mag_) * step_.motor_gain;
  thrust_ = thrust_mag_ * thrust_dir_;

  // The tether's chord, and the catenary's tension when it hangs longer than its stiff limit.
  // Contact flights: the last segment from the virtual reel, the length paid out beyond it.
  const Vec3 rel = position_ - reel_;
  const double chord = rel.norm();
  const Vec3 e = chord > 1e-9 ? Vec3(rel / chord) : Vec3::UnitY();
  const double free = reel_length_ - wrapped_m_;
  const double a = CatenaryFactor(d.tether_mass_kg_per_m * kGravity, rel, chord);
  // The stiff limit matters only where the tether is within it of taut.  Elsewhere an upper bound
  // of it decides every comparison below the same way, and the cube root is not taken: the step is
  // bit for bit the one with the exact limit (each expression is monotone in the limit).
  const double bound = StiffLimitBound(a);
  double limit = -1.0;  // not yet computed
  auto stiff = [&] { return limit >= 0.0 ? limit : (limit = CachedStiffLimit(a)); };
  const double slack = free - chord;
  const double excess = slack >= bound ? slack : std::max(slack, stiff());
  const double catenary = a > 0.0 ? a / std::sqrt(excess) : 0.0;

  // The airframe's forces other than the taut tether's constraint.
  const Vec3 relative_air = velocity_ - (mean_wind_ + gust_.value());
  const Vec3 drag = -drag_coefficient_ * relative_air.norm() * relative_air;
  const double tether_load = 0.5 * d.tether_mass_kg_per_m * kGravity * free;
  const Vec3 force = thrust_ + drag - (d.mass_kg * kGravity + tether_load) * Vec3::UnitY() - catenary * e;
  Vec3 v = velocity_ + force * step_.dt_over_mass;

  // The drum: the motor pulls in with the setpoint, the catenary pulls out, friction resists.  Its
  // speed after this step is bounded by the motor's speed and acceleration and by the length stops.
  // Round contacts with friction the drum feels the airframe's pull by the capstan factor, less
  // while it pays out (the tether slides out over the edges), more while it winds in.
  const double capstan = friction_ > 0.0 && turn_rad_ > 0.0
                             ? std::exp(-friction_ * turn_rad_ * std::tanh(reel_speed_ / kFrictionSpeed))
                             : 1.0;
  double r = reel_speed_ +
             (capstan * catenary - d.reel_tension_n - d.reel_damping_ns_per_m * reel_speed_) * step_.dt_over_drum;
  const double accel_step = p.max_length_accel_mps2 * dt_;
  const double to_max = (p.max_length_m - reel_length_) * step_.inverse_dt,
               to_min = (p.min_length_m - reel_length_) * step_.inverse_dt;
  double hi = std::min({p.max_length_rate_mps, reel_speed_ + accel_step, to_max});
  double lo = std::max({-p.max_length_rate_mps, reel_speed_ - accel_step, to_min});
  // A stop is harder than the motor's acceleration limit: arriving at one, the drum stops there.
  if (hi < lo) {
    if (hi == to_max)
      lo = hi;
    else
      hi = lo;
  }

  // The taut tether: if the chord would come closer to the paid-out length than the stiff limit
  // this step, an impulse along it stops that, shared between the airframe and the drum; if the
  // drum cannot take its share within its bounds, it is held at the bound and the airframe alone
  // takes the impulse.
  // (Round contacts the whole chain's length grows at e . v, the last segment's rate: the taut
  // chain is the shortest on its edges, so the contacts' sliding changes it at second order.)
  auto separation_at = [&](double l) { return (chord - (free - l)) * step_.inverse_dt + e.dot(v) - r; };
  double impulse = 0.0;
  if (separation_at(bound) > 0.0 && separation_at(stiff()) > 0.0) {
    const double taut_length = free - stiff(), separation = separation_at(stiff());
    impulse = capstan == 1.0 ? step_.effective_mass * separation
                             : separation / (step_.inverse_mass + capstan * step_.inverse_drum);
    const double r_shared = r + capstan * impulse * step_.inverse_drum;
    if (r_shared > hi || r_shared < lo) {
      r = std::clamp(r_shared, lo, hi);
      impulse = std::max(0.0, d.mass_kg * ((chord - taut_length) * step_.inverse_dt + e.dot(v) - r));
    } else {
      r = r_shared;
    }
    v -= (impulse * step_.inverse_mass) * e;
  }
  r = std::clamp(r, lo, hi);
  tension_ = impulse * step_.inverse_dt + catenary;

  // Semi-implicit Euler, then the chord projected back within the paid-out length (what the
  // velocity constraint leaves of the sphere's curvature, second order in dt).
  velocity_ = v;
  reel_speed_ = r;
  position_ += velocity_ * dt_;
  reel_length_ += reel_speed_ * dt_;
  const double new_free = reel_length_ - wrapped_m_;
  if (contacts_) {
    const Vec3 new_rel = position_ - reel_;
    const double new_chord = new_rel.norm();
    if (new_chord > new_free - bound && new_chord > new_free - stiff())
      position_ = reel_ + new_rel * ((new_free - stiff()) / new_chord);
  } else {
    const double new_chord = position_.norm();
    if (new_chord > reel_length_ - bound && new_chord > reel_length_ - stiff())
      position_ *= (reel_length_ - stiff()) / new_chord;
  }
  // The ground: an inelastic floor.
  if (position_.y() < 0.0) {
    position_.y() = 0.0;
    if (velocity_.y() < 0.0) velocity_.y() = 0.0;
  }
  if (contacts_) FollowContacts();
  ++step_count_;
  time_s_ = static_cast<double>(step_count_) * dt_;
}

void DynamicPlant::FollowContacts() {
  tether_.MoveTo(position_);
  const TetherChain& chain = tether_.chain();
  reel_ = chain.VirtualReel();
  wrapped_m_ = chain.length_m - (position_ - reel_).norm();
  // The total turn is the capstan's exponent: only friction reads it.
  turn_rad_ = 0.0;
  if (friction_ > 0.0)
    for (std::size_t i = 0; i < chain.contacts.size(); ++i) turn_rad_ += BendAngle(chain, position_, i);
}

}  // namespace tetherplan::model
