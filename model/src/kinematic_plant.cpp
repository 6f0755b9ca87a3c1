#include "tetherplan/model/kinematic_plant.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "tetherplan/model/dynamic_plant.hpp"
#include "tetherplan/model/error.hpp"

namespace tetherplan::model {

namespace {

// One axis: a first-order lag towards the commanded rate, the acceleration bounded, the rate
// bounded.  Returns the new rate.  The lag's reciprocal time constant is multiplied, not divided
// by, at the physics rate.
inline double LagAxis(double rate, double target, double inverse_time_constant, double max_accel, double max_rate,
                      double dt) {
  const double accel = std::clamp((target - rate) * inverse_time_constant, -max_accel, max_accel);
  return std::clamp(rate + accel * dt, -max_rate, max_rate);
}

inline double FiniteOrZero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

std::unique_ptr<Plant> MakePlant(const PlantParams& params) {
  if (params.model == PlantModel::kDynamic) return std::make_unique<DynamicPlant>(params);
  return std::make_unique<KinematicPlant>(params);
}

KinematicPlant::KinematicPlant(const PlantParams& params) : params_(params) {
  const std::string why = params.Validate();
  if (!why.empty()) throw Error(ErrorKind::kMalformedInput, "plant: " + why);
  dt_ = 1.0 / params_.physics_rate_hz;
  // Bounded, so that a subnormal time constant (valid: only > 0 is required) gives no 0 * inf.
  inverse_reel_time_constant_ = std::min(1.0 / params_.reel_time_constant_s, 1e300);
  inverse_airframe_time_constant_ = std::min(1.0 / params_.airframe_time_constant_s, 1e300);
  const double slow_dt = dt_ * kSlowDivider;
  gust_.Configure(params_.gust_std_mps, params_.gust_time_constant_s, slow_dt);
  sensor_.Configure(params_, slow_dt);
  min_elev_ = params_.min_elevation_deg * kDegToRad;
  max_elev_ = params_.max_elevation_deg * kDegToRad;
  Reset(TetherState{params_.min_length_m, min_elev_, 0.0}, 0);
}

void KinematicPlant::SetContactEdges(std::vector<ContactEdge> edges) {
  contacts_ = !edges.empty();
  tether_ = WrappedTether(std::move(edges));
}

void KinematicPlant::Reset(const TetherState& start, std::uint64_t seed) {
  state_.length = std::clamp(FiniteOrZero(start.length), params_.min_length_m, params_.max_length_m);
  state_.elevation = std::clamp(FiniteOrZero(start.elevation), min_elev_, max_elev_);
  state_.azimuth = WrapAngle(FiniteOrZero(start.azimuth));
  reel_ = Vec3::Zero();
  wrapped_length_ = 0.0;
  if (contacts_) tether_.Reset(ToCartesian(state_));
  StartTrial(seed);
}

void KinematicPlant::ResetWrapped(const Vec3& uav, const std::vector<int>& wrapped, std::uint64_t seed) {
  if (!contacts_ || wrapped.empty()) {
    Reset(ToTether(uav).state, seed);
    return;
  }
  tether_.ResetWrapped(uav, wrapped);
  reel_ = tether_.chain().VirtualReel();
  state_ = ToTether(uav - reel_).state;
  wrapped_length_ = tether_.chain().length_m - state_.length;
  StartTrial(seed);
}

void KinematicPlant::StartTrial(std::uint64_t seed) {
  rates_ = TetherState{};
  command_ = TetherState{};
  time_s_ = 0.0;
  step_count_ = 0;
  wind_rng_.Seed(DeriveSeed(seed, 1));
  gust_.Start(wind_rng_);
  sensor_.Reset(seed, state_);
  UpdateSlowProcesses();
}

void KinematicPlant::Command(const TetherState& rates) {
  command_.length = FiniteOrZero(rates.length);
  command_.elevation = FiniteOrZero(rates.elevation);
  command_.azimuth = FiniteOrZero(rates.azimuth);
}

void KinematicPlant::UpdateSlowProcesses() {
  // Gust and drift advance one slow step; the gust is projected onto the tether axes and held
  // until the next slow step (the gusts' time constant is seconds, the hold 10 ms).
  if (step_count_ > 0) {
    gust_.Advance(wind_rng_);
    sensor_.AdvanceDrift();
  }
  const TetherBasis b = Basis(StateTrig());
  const double l = state_.length;
  const double horizontal = l * b.elevation.y();  // l cos(theta) > 0: elevation stops short of 90
  const Vec3& gust = gust_.value();
  gust_rates_.length = gust.dot(b.radial);
  gust_rates_.elevation = gust.dot(b.elevation) / l;
  gust_rates_.azimuth = gust.dot(b.azimuth) / horizontal;
}

void KinematicPlant::Step() {
  if (step_count_ % kSlowDivider == 0) UpdateSlowProcesses();
  const PlantParams& p = params_;
  // The gust adds to what each axis' loop is driven towards; the loops' limits still hold.
  rates_.length = LagAxis(rates_.length, command_.length + gust_rates_.length, inverse_reel_time_constant_,
                          p.max_length_accel_mps2, p.max_length_rate_mps, dt_);
  rates_.elevation = LagAxis(rates_.elevation, command_.elevation + gust_rates_.elevation,
                             inverse_airframe_time_constant_, p.max_angular_accel_radps2, p.max_elevation_rate_radps, dt_);
  rates_.azimuth = LagAxis(rates_.azimuth, command_.azimuth + gust_rates_.azimuth, inverse_airframe_time_constant_,
                           p.max_angular_accel_radps2, p.max_azimuth_rate_radps, dt_);

  state_.length += rates_.length * dt_;
  state_.elevation += rates_.elevation * dt_;
  state_.azimuth = WrapAngle(state_.azimuth + rates_.azimuth * dt_);

  // Hard stops: the reel saturates at its limits, the airframe cannot pass its elevation limit
  // nor the ground.  Motion into a stop is absorbed.  About a virtual reel the limits are the
  // whole chain's (the length), the segment's own shortest (5 cm: the UAV may pass close to an
  // edge it wraps round) and the ground below the contact.
  const bool wrapped = contacts_ && wrapped_length_ > 0.0;
  const double max_length = p.max_length_m - wrapped_length_;
  const double min_length = wrapped ? std::max(p.min_length_m - wrapped_length_, 0.05) : p.min_length_m;
  if (state_.length > max_length) {
    state_.length = max_length;
    rates_.length = std::min(rates_.length, 0.0);
  } else if (state_.length < min_length) {
    state_.length = min_length;
    rates_.length = std::max(rates_.length, 0.0);
  }
  const double min_elev =
      wrapped ? std::max(std::asin(std::clamp(-reel_.y() / state_.length, -1.0, 1.0)), -max_elev_) : min_elev_;
  if (state_.elevation > max_elev_) {
    state_.elevation = max_elev_;
    rates_.elevation = std::min(rates_.elevation, 0.0);
  } else if (state_.elevation < min_elev) {
    state_.elevation = min_elev;
    rates_.elevation = std::max(rates_.elevation, 0.0);
  }
  if (contacts_) FollowContacts();
  ++step_count_;
  time_s_ = static_cast<double>(step_count_) * dt_;
}

const TetherTrig& KinematicPlant::StateTrig() const {
  std::uint64_t e = 0, a = 0;
  std::memcpy(&e, &state_.elevation, sizeof e);
  std::memcpy(&a, &state_.azimuth, sizeof a);
  if (!trig_.valid || e != trig_.elevation_bits || a != trig_.azimuth_bits) trig_ = {true, e, a, TrigOf(state_)};
  return trig_.trig;
}

void KinematicPlant::FollowContacts() {
  const Vec3 p = reel_ + ToCartesian(state_.length, StateTrig());
  tether_.MoveTo(p);
  const Vec3& reel = tether_.chain().VirtualReel();
  if (reel != reel_) {
    // The UAV's velocity (Eq. 1 differentiated: the Jacobian's columns are the basis scaled by
    // 1, L and L cos(theta)), re-expressed as rates about the new reel.
    const TetherBasis b = Basis(state_);
    const Vec3 v = rates_.length * b.radial + state_.length * rates_.elevation * b.elevation +
                   state_.length * b.elevation.y() * rates_.azimuth * b.azimuth;
    reel_ = reel;
    state_ = ToTether(p - reel_).state;
    const TetherBasis nb = Basis(state_);
    const double l = std::max(state_.length, 1e-9);
    rates_.length = v.dot(nb.radial);
    rates_.elevation = v.dot(nb.elevation) / l;
    rates_.azimuth = v.dot(nb.azimuth) / std::max(l * nb.elevation.y(), 1e-9);
  }
  wrapped_length_ = tether_.chain().length_m - state_.length;
}

SensorReading KinematicPlant::Sense() {
  const PlantParams& p = params_;
  // The sagging tether meets the airframe steeper than the chord, so its direction there reads
  // a higher elevation; the localiser removes all but the residual fraction of that.
  TetherState seen = state_;
  seen.elevation += p.catenary_sag_deg_per_m * kDegToRad * state_.length * p.catenary_residual_fraction;
  // Without sag `seen` is the state itself (compared bit for bit): its basis is the cached one.
  std::uint64_t seen_bits = 0, state_bits = 0;
  std::memcpy(&seen_bits, &seen.elevation, sizeof seen_bits);
  std::memcpy(&state_bits, &state_.elevation, sizeof state_bits);
  // Contact flights: the encoder counts the whole chain, and the angle sensor reads the last
  // segment's direction at the airframe, its drift an error of that direction as for a tether of
  // the whole length (the dynamic plant's sensing: DynamicPlant::Sense).  So behind a contact the
  // localiser is off by the drift, as with the tether straight, once the contacts' sliding is
  // counted.  (Until 2026-12-24 the drift offset the last segment about its virtual reel: an angle
  // error of delta / l, 8 deg for a last segment of 1 m, which the contact's slide then amplified
  // to (1 + A / l) delta: 0.51-0.92 m at the 95th percentile behind one contact against 0.39-0.43 m
  // straight, tetherplan_contact_flights; docs/planner.md.)
  const double length = contacts_ ? state_.length + wrapped_length_ : state_.length;
  return seen_bits == state_bits ? sensor_.Read(time_s_, length, Basis(StateTrig()))
                                 : sensor_.Read(time_s_, length, seen);
}

}  // namespace tetherplan::model
