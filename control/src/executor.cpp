#include "tetherplan/control/executor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "tetherplan/model/error.hpp"

namespace tetherplan::control {

const char* ToString(ExecutorState s) {
  switch (s) {
    case ExecutorState::kRunning:
      return "running";
    case ExecutorState::kCompleted:
      return "completed";
    case ExecutorState::kStuck:
      return "stuck";
    case ExecutorState::kFault:
      return "fault";
  }
  return "running";
}

const char* ToString(StepStatus s) {
  switch (s) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kDegraded:
      return "degraded";
    case StepStatus::kHolding:
      return "holding";
  }
  return "ok";
}

std::string ExecutorOptions::Validate() const {
  std::string why = position.Validate();
  if (why.empty()) why = velocity.Validate();
  if (why.empty()) why = limits.Validate();
  if (!why.empty()) return why;
  std::ostringstream os;
  auto positive = [&](const char* name, double v) {
    if (os.tellp() == 0 && !(std::isfinite(v) && v > 0.0)) os << name << " = " << v << " must be finite and > 0";
  };
  positive("control_rate_hz", control_rate_hz);
  positive("pass_radius_factor", pass_radius_factor);
  positive("stuck_time_s", stuck_time_s);
  positive("stuck_progress_m", stuck_progress_m);
  positive("frozen_time_s", frozen_time_s);
  positive("recovery.after_s", recovery.after_s);
  if (os.tellp() == 0 && !(std::isfinite(recovery.escape_elevation_deg) && recovery.escape_elevation_deg > 0.0 &&
                           recovery.escape_elevation_deg < 90.0))
    os << "recovery.escape_elevation_deg = " << recovery.escape_elevation_deg << " must be within (0, 90)";
  if (os.tellp() == 0 && !(recovery.max_attempts >= 0 && recovery.max_attempts <= 100))
    os << "recovery.max_attempts = " << recovery.max_attempts << " must be within [0, 100]";
  positive("guard.enter_radius_m", guard.enter_radius_m);
  if (os.tellp() == 0 && !(std::isfinite(guard.lookahead_m) && guard.lookahead_m >= 0.0))
    os << "guard.lookahead_m = " << guard.lookahead_m << " must be finite and >= 0";
  if (os.tellp() == 0 && !(std::isfinite(contact.hysteresis_deg) && contact.hysteresis_deg > 0.0 &&
                           contact.hysteresis_deg < 45.0))
    os << "contact.hysteresis_deg = " << contact.hysteresis_deg << " must be within (0, 45)";
  if (os.tellp() == 0 && control_rate_hz > 10000.0)
    os << "control_rate_hz = " << control_rate_hz << " must be <= 10000";
  if (os.tellp() == 0 && pass_radius_factor < 1.0)
    os << "pass_radius_factor = " << pass_radius_factor << " must be >= 1";
  if (os.tellp() == 0 && !(guard.exit_elevation_deg <= guard.enter_elevation_deg))
    os << "guard.exit_elevation_deg = " << guard.exit_elevation_deg
       << " must be <= guard.enter_elevation_deg = " << guard.enter_elevation_deg;
  if (os.tellp() == 0 && !(guard.exit_radius_m >= guard.enter_radius_m))
    os << "guard.exit_radius_m = " << guard.exit_radius_m
       << " must be >= guard.enter_radius_m = " << guard.enter_radius_m;
  return os.str();
}

namespace {
ExecutorOptions Checked(const ExecutorOptions& options) {
  const std::string why = options.Validate();
  if (!why.empty()) throw Error(ErrorKind::kMalformedInput, "executor: " + why);
  return options;
}
bool Finite(const TetherState& q) {
  return std::isfinite(q.length) && std::isfinite(q.elevation) && std::isfinite(q.azimuth);
}
bool Identical(const TetherState& a, const TetherState& b) {
  return a.length == b.length && a.elevation == b.elevation && a.azimuth == b.azimuth;
}
}  // namespace

bool LegNearApex(const Vec3& a, const Vec3& b, const SingularityGuard& guard) {
  const int samples = 1 + static_cast<int>((b - a).norm() / 0.01);
  // A sample clearly away from both limits (by a relative 1e-9, far beyond the few ulps by which
  // the exact test's trigonometry can differ from this one's algebra) needs no trigonometry: the
  // answer is the exact test's, and every executor's Reset and every plan asks it at each 1 cm.
  const double exit_rad = guard.exit_elevation_deg * model::kDegToRad;
  const bool filter = exit_rad > 0.0 && exit_rad < 0.5 * model::kPi && guard.exit_radius_m >= 0.0;
  const double tan_exit = filter ? std::tan(exit_rad) * (1.0 - 1e-9) : 0.0;
  const double radius = guard.exit_radius_m * (1.0 + 1e-9) + 1e-12;
  for (int k = 0; k <= samples; ++k) {
    const Vec3 p = a + (b - a) * (static_cast<double>(k) / samples);
    if (filter) {
      const double h = std::hypot(p.x(), p.z());
      if (h > radius && p.y() < tan_exit * h) continue;
    }
    const model::TetherState q = model::ToTether(p).state;
    if (q.elevation * model::kRadToDeg >= guard.exit_elevation_deg ||
        q.length * std::cos(q.elevation) <= guard.exit_radius_m)
      return true;
  }
  return false;
}

Executor::Executor(const ExecutorOptions& options)
    : options_(Checked(options)), dt_s_(1.0 / options.control_rate_hz), position_(options.position) {}

void Executor::ResetContacts(const std::vector<model::ContactEdge>* edges) {
  const std::size_t n = waypoints_.size();
  contacts_ = false;
  for (const Waypoint& w : waypoints_) contacts_ = contacts_ || !w.contacts.empty();
  reel_at_.assign(n, Vec3::Zero());
  wrapped_at_.assign(n, 0.0);
  transition_.assign(n, 0);
  switch_axis_.assign(n, Vec3::Zero());
  switch_normal_.assign(n, Vec3::Zero());
  switch_threshold_.assign(n, 0.0);
  invalid_chain_ = false;
  if (!contacts_) return;
  for (std::size_t k = 0; k < n; ++k) {
    const ChainReel r = ReelOf(waypoints_[k].contacts);
    reel_at_[k] = r.reel;
    wrapped_at_[k] = r.wrapped_m;
  }
  // The switch each leg plans: its ends' chains the same edges but for one at the end.
  auto same_edges = [&](const std::vector<TetherContact>& a, const std::vector<TetherContact>& b, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i)
      if (a[i].edge != b[i].edge) return false;
    return true;
  };
  for (std::size_t k = 1; k < n; ++k) {
    const auto& before = waypoints_[k - 1].contacts;
    const auto& after = waypoints_[k].contacts;
    const std::size_t common = std::min(before.size(), after.size());
    const bool adjacent = before.size() + 1 >= after.size() && after.size() + 1 >= before.size();
    if (!adjacent || !same_edges(before, after, common)) {
      invalid_chain_ = true;
      return;
    }
    if (before.size() == after.size()) continue;
    transition_[k] = after.size() > before.size() ? 1 : -1;
    // The pivot (the contact gained or lost) and the point before it; the side the tether turns
    // to round it, from the first waypoint on the wrapped side whose turn there is clear.
    const bool wrap = transition_[k] > 0;
    const auto& wrapped = wrap ? after : before;
    const Vec3 pivot = wrapped.back().at;
    const Vec3 behind = wrapped.size() >= 2 ? wrapped[wrapped.size() - 2].at : Vec3::Zero();
    const Vec3 axis = (pivot - behind).normalized();
    switch_axis_[k] = axis;
    const int step = wrap ? 1 : -1;
    const int edge = wrapped.back().edge;
    const bool known = edges && edge >= 0 && edge < static_cast<int>(edges->size());
    const Vec3 along = known ? Vec3((*edges)[static_cast<std::size_t>(edge)].b - (*edges)[static_cast<std::size_t>(edge)].a)
                             : Vec3::Zero();
    for (int j = wrap ? static_cast<int>(k) : static_cast<int>(k) - 1; j >= 0 && j < static_cast<int>(n); j += step) {
      const auto& chain = waypoints_[static_cast<std::size_t>(j)].contacts;
      if (chain.size() != wrapped.size() || chain.back().edge != wrapped.back().edge) break;
      const Vec3 out = waypoints_[static_cast<std::size_t>(j)].position - chain.back().at;
      const Vec3 normal = axis.cross(out);
      if (normal.norm() > 1e-3 * out.norm()) {
        // About the edge, signed as the plan turns round it; or the plan's turn itself.
        const bool about_edge = known && along.norm() > 0.0;
        switch_normal_[k] = about_edge ? Vec3(along.normalized() * (normal.dot(along) >= 0.0 ? 1.0 : -1.0))
                                       : Vec3(normal.normalized());
        break;
      }
    }
    if (switch_normal_[k].squaredNorm() == 0.0) {
      invalid_chain_ = true;
      continue;
    }
    // The threshold: the hysteresis, or half the turn the plan itself makes at the leg's end when
    // that is less (a waypoint just past the line, an unwrap's via point on it).  Where the plan
    // turns little the two reels put the UAV nearly at the same place, so confirming early on
    // noise costs little, and a threshold the plan never reaches would hold the flight short.
    const Vec3& end = waypoints_[k].position;
    const Vec3 from = wrap ? pivot : behind;
    const double planned = (end - from).norm() > 0.0
                               ? axis.cross((end - from).normalized()).dot(switch_normal_[k]) * (wrap ? 1.0 : -1.0)
                               : 0.0;
    switch_threshold_[k] =
        std::clamp(0.5 * planned, 0.0, std::sin(options_.contact.hysteresis_deg * model::kDegToRad));
  }
}

void Executor::Reset(const WaypointList& waypoints, const std::vector<model::ContactEdge>* edges) {
  waypoints_ = waypoints;
  ResetContacts(edges);
  waypoint_tether_.clear();
  waypoint_tether_.reserve(waypoints.size());
  for (std::size_t k = 0; k < waypoints_.size(); ++k)
    waypoint_tether_.push_back(model::ToTether(waypoints_[k].position - reel_at_[k]).state);
  leg_near_apex_.assign(waypoints_.size(), 0);
  escape_.assign(waypoints_.size(), TetherState{});
  const double escape_rad = options_.recovery.escape_elevation_deg * model::kDegToRad;
  for (std::size_t k = 0; k < waypoints_.size(); ++k) {
    // About the waypoint's own reel (the origin without contacts; subtracting zero is exact).
    const Vec3& reel = reel_at_[k];
    if (k > 0)
      leg_near_apex_[k] =
          LegNearApex(waypoints_[k - 1].position - reel, waypoints_[k].position - reel, options_.guard) ? 1 : 0;
    // The escape point: the waypoint's side of the reel.  A waypoint (nearly) over the reel has
    // no azimuth of its own; its leg's horizontal direction, continued beyond it, gives one.
    TetherState e = waypoint_tether_[k];
    const Vec3 w = waypoints_[k].position - reel;
    if (std::hypot(w.x(), w.z()) < 0.05 && k > 0) {
      const Vec3 d = waypoints_[k].position - waypoints_[k - 1].position;
      if (std::hypot(d.x(), d.z()) > 1e-9) e.azimuth = model::ToTether(Vec3(d.x(), 0.0, d.z())).state.azimuth;
    }
    e.elevation = std::min(e.elevation, escape_rad);
    escape_[k] = e;
  }
  position_.Reset();
  current_ = 0;
  guard_active_ = false;
  has_mode_ = false;
  state_ = waypoints_.empty() ? ExecutorState::kCompleted : ExecutorState::kRunning;
  fault_reason_ = "";
  switches_ = 0;
  recovering_ = false;
  attempts_ = 0;
  recoveries_ = 0;
  best_escape_distance_ = 0.0;
  best_distance_ = std::numeric_limits<double>::infinity();
  last_progress_time_s_ = 0.0;
  has_reading_ = false;
  commanding_ = false;
  unchanged_since_s_ = 0.0;
  leg_start_ = waypoints_.empty() ? Vec3::Zero() : waypoints_.front().position;
  switched_chain_ = false;
  flying_on_ = false;
  unconfirmed_ = false;
  reel_ = waypoints_.empty() ? Vec3::Zero() : reel_at_.front();
  wrapped_ = waypoints_.empty() ? 0.0 : wrapped_at_.front();
}

void Executor::Localise(const TetherState& sensed, const model::TetherBasis& basis, TetherState& last, Vec3& p) {
  last = sensed;
  if (!contacts_) {
    p = sensed.length * basis.radial;
    return;
  }
  const int k = current_;
  if (k == 0 || (transition_[k] == 0 && reel_at_[k - 1] == reel_at_[k] && wrapped_at_[k - 1] == wrapped_at_[k])) {
    reel_ = reel_at_[k];
    wrapped_ = wrapped_at_[k];
  } else if (transition_[k] == 0) {
    // The same edges at both ends, the contacts sliding along them: the reel and the wrapped
    // length interpolated by how far along the leg the UAV is (placed about the leg's first reel).
    const Vec3& a = waypoints_[k - 1].position;
    const Vec3 leg = waypoints_[k].position - a;
    const Vec3 p0 = reel_at_[k - 1] + (sensed.length - wrapped_at_[k - 1]) * basis.radial;
    const double f = leg.squaredNorm() > 0.0 ? std::clamp((p0 - a).dot(leg) / leg.squaredNorm(), 0.0, 1.0) : 1.0;
    reel_ = reel_at_[k - 1] + f * (reel_at_[k] - reel_at_[k - 1]);
    wrapped_ = wrapped_at_[k - 1] + f * (wrapped_at_[k] - wrapped_at_[k - 1]);
  } else {
    // The planned wrap (unwrap): the sensed last segment's side of the line through the pivot.
    const double side = switch_axis_[k].cross(basis.radial).dot(switch_normal_[k]);
    const double toward = transition_[k] > 0 ? side : -side;
    const double h = switch_threshold_[k];
    if (!switched_chain_ && toward > h)
      switched_chain_ = true;
    else if (switched_chain_ && toward < -h)
      switched_chain_ = false;
    const int from = switched_chain_ ? k : k - 1;
    reel_ = reel_at_[from];
    wrapped_ = wrapped_at_[from];
  }
  last.length = std::max(sensed.length - wrapped_, 1e-3);
  p = reel_ + last.length * basis.radial;
}

Vec3 Executor::EscapePoint(int k) const {
  const Vec3 e = model::ToCartesian(escape_[k]);
  return contacts_ ? Vec3(reel_at_[k] + e) : e;
}

TetherState Executor::EscapeSetpoint(int k) const {
  if (reel_ == reel_at_[k]) return escape_[k];
  return model::ToTether(EscapePoint(k) - reel_).state;
}

ExecutorState Executor::Hold(ExecutorOutput& out, ExecutorState state) {
  out.rates = TetherState{};
  out.status = StepStatus::kHolding;
  state_ = state;
  commanding_ = false;
  return state_;
}

double Executor::DistanceToWaypoint(const Vec3& p, int k) const {
  const Vec3& w = waypoints_[k].position;
  const double direct = (p - w).norm();
  const TetherState& q = waypoint_tether_[k];
  const double stop = options_.limits.max_elevation_deg * model::kDegToRad;
  if (!(q.elevation > stop)) return direct;
  // Above the elevation stop: its nearest reachable point is at the stop, on the UAV's side (the
  // circle of reachable points nearest to it), at this distance from the waypoint.
  const double gap = 2.0 * q.length * std::sin(0.5 * (q.elevation - stop));
  if (!(gap < waypoints_[k].acceptance_radius_m)) return direct;
  const Vec3 r = p - reel_at_[k];  // about the waypoint's reel
  const double h = std::hypot(r.x(), r.z());
  const double azimuth = h > 1e-9 ? std::atan2(r.x(), r.z()) : q.azimuth;  // Eq. 2
  const Vec3 reachable = model::ToCartesian(TetherState{q.length, stop, azimuth});
  return std::min(direct, (r - reachable).norm());
}

bool Executor::Reached(const Vec3& p, int k) const {
  const Waypoint& w = waypoints_[k];
  if (transition_[k] != 0 && !switched_chain_) return false;  // the leg's wrap or unwrap not confirmed yet
  const double d = DistanceToWaypoint(p, k);
  if (d <= w.acceptance_radius_m) return true;
  // The last waypoint needs acceptance; the others also count as reached once the UAV, near
  // enough, has crossed the plane through the waypoint normal to the leg ending there.
  if (k + 1 >= static_cast<int>(waypoints_.size())) return false;
  const Vec3 leg = w.position - leg_start_;
  if (leg.squaredNorm() <= 0.0) return false;
  return d <= options_.pass_radius_factor * w.acceptance_radius_m && (p - w.position).dot(leg) > 0.0;
}

bool Executor::NearApex(const TetherState& sensed) const {
  return guard_active_ || leg_near_apex_[current_] ||
         sensed.elevation * model::kRadToDeg >= options_.guard.exit_elevation_deg;
}

void Executor::StartWaypoint(const Vec3& p, double now) {
  switched_chain_ = false;
  flying_on_ = false;
  best_distance_ = DistanceToWaypoint(p, current_);
  last_progress_time_s_ = now;
  recovering_ = false;
  attempts_ = 0;
}

TetherState Executor::PositionSetpoint(const Vec3& p) const {
  // The composite's position control follows a point moving along the leg; the paper's position
  // control (ControllerKind::kPosition) aims at the waypoint itself, as Eq. 3 states.
  // About the reel the executor believes the last segment is on (the waypoint's own, mostly).
  if (Aimed() != current_) return model::ToTether(waypoints_[Aimed()].position - reel_).state;
  const bool own_reel = reel_ == reel_at_[current_];
  const TetherState at_waypoint =
      own_reel ? waypoint_tether_[current_] : model::ToTether(waypoints_[current_].position - reel_).state;
  if (!(options_.controller == ControllerKind::kComposite && options_.guard.lookahead_m > 0.0 &&
        (guard_active_ || leg_near_apex_[current_])))
    return at_waypoint;
  const Vec3 a = leg_start_, b = waypoints_[current_].position;
  const Vec3 leg = b - a;
  const double length = leg.norm();
  if (length <= 0.0) return at_waypoint;
  const double along = std::clamp((p - a).dot(leg) / length + options_.guard.lookahead_m, 0.0, length);
  return model::ToTether(a + leg * (along / length) - reel_).state;
}

Primitive Executor::ChooseMode(const TetherState& sensed, const Vec3& p_sensed, int k) {
  switch (options_.controller) {
    case ControllerKind::kPosition:
      return Primitive::kPosition;
    case ControllerKind::kVelocity:
      return Primitive::kVelocity;
    case ControllerKind::kComposite:
      break;
  }
  // Hysteresis on the sensed elevation and horizontal radius (Sec. VI: "switches to position
  // control when the UAV comes close to singularity").
  const SingularityGuard& g = options_.guard;
  const double elevation_deg = sensed.elevation * model::kRadToDeg;
  const Vec3 r = p_sensed - reel_;  // about the virtual reel (the origin without contacts)
  const double radius = std::hypot(r.x(), r.z());
  if (guard_active_) {
    if (elevation_deg < g.exit_elevation_deg && radius > g.exit_radius_m) guard_active_ = false;
  } else if (elevation_deg >= g.enter_elevation_deg || radius <= g.enter_radius_m) {
    guard_active_ = true;
  }
  return guard_active_ && waypoints_[k].guarded ? Primitive::kPosition : waypoints_[k].mode;
}

// A wrap or unwrap the plan makes at this waypoint and the sensing has not shown after half the
// stuck time, the UAV at the waypoint as it believes: the localiser's error may hold it short of
// the plane in which the tether wraps (its 95 % is 0.39 m, a waypoint may be 0.4 m past it), so
// it flies on towards the next waypoint, which the plan puts farther past, until the switch is
// sensed (docs/control.md).  The stuck time starts again for it.
void Executor::FlyOnIfUnsensed(double distance, double now) {
  if (contacts_ && !flying_on_ && transition_[current_] != 0 && !switched_chain_ &&
      current_ + 1 < static_cast<int>(waypoints_.size()) && now - last_progress_time_s_ >= 0.5 * options_.stuck_time_s &&
      distance <= waypoints_[current_].acceptance_radius_m) {
    flying_on_ = true;
    last_progress_time_s_ = now;
    position_.Reset();
  }
}

ExecutorState Executor::Step(const model::SensorReading& reading, ExecutorOutput& out) {
  out.switched = false;
  out.advanced = false;
  out.waypoint = current_;
  out.mode = mode_;
  if (state_ != ExecutorState::kRunning) return Hold(out, state_);

  // Faults first: a reading that cannot be trusted gets no command.
  const TetherState& reading_tether = reading.tether;
  if (invalid_chain_) {
    fault_reason_ = "contact_plan_invalid";
    return Hold(out, ExecutorState::kFault);
  }
  if (!Finite(reading_tether) || !std::isfinite(reading.time_s)) {
    fault_reason_ = "sensor_non_finite";
    return Hold(out, ExecutorState::kFault);
  }
  const double now = reading.time_s;
  if (!has_reading_ || !Identical(reading_tether, last_reading_)) {
    last_reading_ = reading_tether;
    unchanged_since_s_ = now;
    has_reading_ = true;
  } else if (commanding_ && now - unchanged_since_s_ >= options_.frozen_time_s) {
    fault_reason_ = "sensor_frozen";
    return Hold(out, ExecutorState::kFault);
  }

  // The tether basis once per step: it gives the sensed position (Eq. 1) and the velocity
  // command's Jacobian alike.  `sensed` is the last segment about its virtual reel (the tether
  // itself without contacts).
  const model::TetherBasis basis = model::Basis(reading_tether);
  TetherState sensed;
  Vec3 p_s;
  Localise(reading_tether, basis, sensed, p_s);
  out.sensed_position = p_s;
  const int last = static_cast<int>(waypoints_.size()) - 1;
  // Waypoint sequencing (several at once when the UAV is already past them).
  while (Reached(p_s, current_)) {
    out.advanced = true;
    if (current_ == last) return Hold(out, ExecutorState::kCompleted);
    leg_start_ = waypoints_[current_].position;
    ++current_;
    StartWaypoint(p_s, now);
    if (contacts_) Localise(reading_tether, basis, sensed, p_s);  // the new leg's reel
  }
  out.sensed_position = p_s;
  out.waypoint = current_;

  // Progress towards the current waypoint; without it, the apex recovery (where it applies),
  // then stuck.
  const double distance = DistanceToWaypoint(p_s, current_);
  const ApexRecovery& rec = options_.recovery;
  if (distance < best_distance_ - options_.stuck_progress_m) {
    best_distance_ = distance;
    last_progress_time_s_ = now;
    recovering_ = false;
  } else if (recovering_) {
    // The escape point reached, or progress towards it: the recovery goes on, or has done its work.
    const double to_escape = (p_s - EscapePoint(current_)).norm();
    if (to_escape <= waypoints_[current_].acceptance_radius_m) {
      recovering_ = false;
      last_progress_time_s_ = now;
      best_distance_ = distance;
    } else if (to_escape < best_escape_distance_ - options_.stuck_progress_m) {
      best_escape_distance_ = to_escape;
      last_progress_time_s_ = now;
    }
  }
  FlyOnIfUnsensed(distance, now);
  // Each recovery attempt has stuck_time_s to make progress; the first starts after after_s.
  const double stalled_s = now - last_progress_time_s_;
  // An unguarded composite leg flies as the paper's velocity control, and a stall near the apex
  // there is left to it for the whole stuck time: some flights hold still for seconds and then go
  // on (one in 25 on path 2 in the dynamic plant).  Only a stall that would end the flight stuck
  // (about one in a thousand there, held at 76-77 deg; docs/safety.md) gets the composite's
  // recovery instead, so every flight the paper's primitive finishes is flown exactly as before.
  const bool guarded = waypoints_[current_].guarded;
  const bool may_recover = rec.enabled && options_.controller != ControllerKind::kVelocity &&
                           attempts_ < rec.max_attempts && NearApex(sensed);
  const double first_attempt_s = guarded ? rec.after_s : options_.stuck_time_s;
  if (may_recover && stalled_s >= (recovering_ ? options_.stuck_time_s : first_attempt_s)) {
    recovering_ = true;
    ++attempts_;
    ++recoveries_;
    best_escape_distance_ = (p_s - EscapePoint(current_)).norm();
    last_progress_time_s_ = now;
    position_.Reset();
  } else if (stalled_s >= options_.stuck_time_s) {
    unconfirmed_ = transition_[current_] != 0 && !switched_chain_;
    return Hold(out, ExecutorState::kStuck);
  }

  // The guard's hysteresis follows the sensing even while a recovery overrides the primitive.
  const Primitive chosen = ChooseMode(sensed, p_s, current_);
  const Primitive mode = recovering_ ? Primitive::kPosition : chosen;
  if (has_mode_ && mode != mode_) {
    out.switched = true;
    ++switches_;
    // A fresh PD loop: the error history belongs to the other primitive's flight.
    if (mode == Primitive::kPosition) position_.Reset();
  }
  mode_ = mode;
  has_mode_ = true;
  out.mode = mode;

  StepStatus status = StepStatus::kOk;
  if (mode == Primitive::kPosition) {
    // Independent loops saturate independently.
    const TetherState setpoint = recovering_ ? EscapeSetpoint(current_) : PositionSetpoint(p_s);
    out.rates = options_.limits.ClampEachAxis(position_.Step(setpoint, sensed, dt_s_));
  } else {
    const Vec3& aim = waypoints_[Aimed()].position;
    const VelocityCommand v =
        ComputeVelocityCommand(sensed, basis, aim - reel_, waypoints_[current_].speed_mps, options_.velocity);
    out.rates = options_.limits.ScaleUniformly(v.rates);
    // Degraded: singular or damped, or so close to the apex that the exact rates are beyond the
    // actuators and had to be scaled down.
    if (v.degraded || !options_.limits.Contains(v.rates)) status = StepStatus::kDegraded;
  }
  out.status = status;
  commanding_ = out.rates.length != 0.0 || out.rates.elevation != 0.0 || out.rates.azimuth != 0.0;
  return state_;
}

}  // namespace tetherplan::control
