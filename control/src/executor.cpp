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

void Executor::Reset(const WaypointList& waypoints) {
  waypoints_ = waypoints;
  waypoint_tether_.clear();
  waypoint_tether_.reserve(waypoints.size());
  for (const Waypoint& w : waypoints_) waypoint_tether_.push_back(model::ToTether(w.position).state);
  leg_near_apex_.assign(waypoints_.size(), 0);
  escape_.assign(waypoints_.size(), TetherState{});
  const double escape_rad = options_.recovery.escape_elevation_deg * model::kDegToRad;
  for (std::size_t k = 0; k < waypoints_.size(); ++k) {
    if (k > 0)
      leg_near_apex_[k] = LegNearApex(waypoints_[k - 1].position, waypoints_[k].position, options_.guard) ? 1 : 0;
    // The escape point: the waypoint's side of the reel.  A waypoint (nearly) over the reel has
    // no azimuth of its own; its leg's horizontal direction, continued beyond it, gives one.
    TetherState e = waypoint_tether_[k];
    const Vec3& w = waypoints_[k].position;
    if (std::hypot(w.x(), w.z()) < 0.05 && k > 0) {
      const Vec3 d = w - waypoints_[k - 1].position;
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
  const double h = std::hypot(p.x(), p.z());
  const double azimuth = h > 1e-9 ? std::atan2(p.x(), p.z()) : q.azimuth;  // Eq. 2
  const Vec3 reachable = model::ToCartesian(TetherState{q.length, stop, azimuth});
  return std::min(direct, (p - reachable).norm());
}

bool Executor::Reached(const Vec3& p, int k) const {
  const Waypoint& w = waypoints_[k];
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
  best_distance_ = DistanceToWaypoint(p, current_);
  last_progress_time_s_ = now;
  recovering_ = false;
  attempts_ = 0;
}

TetherState Executor::PositionSetpoint(const Vec3& p) const {
  // The composite's position control follows a point moving along the leg; the paper's position
  // control (ControllerKind::kPosition) aims at the waypoint itself, as Eq. 3 states.
  if (!(options_.controller == ControllerKind::kComposite && options_.guard.lookahead_m > 0.0 &&
        (guard_active_ || leg_near_apex_[current_])))
    return waypoint_tether_[current_];
  const Vec3 a = leg_start_, b = waypoints_[current_].position;
  const Vec3 leg = b - a;
  const double length = leg.norm();
  if (length <= 0.0) return waypoint_tether_[current_];
  const double along = std::clamp((p - a).dot(leg) / length + options_.guard.lookahead_m, 0.0, length);
  return model::ToTether(a + leg * (along / length)).state;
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
  const double radius = std::hypot(p_sensed.x(), p_sensed.z());
  if (guard_active_) {
    if (elevation_deg < g.exit_elevation_deg && radius > g.exit_radius_m) guard_active_ = false;
  } else if (elevation_deg >= g.enter_elevation_deg || radius <= g.enter_radius_m) {
    guard_active_ = true;
  }
  return guard_active_ && waypoints_[k].guarded ? Primitive::kPosition : waypoints_[k].mode;
}

ExecutorState Executor::Step(const model::SensorReading& reading, ExecutorOutput& out) {
  out.switched = false;
  out.advanced = false;
  out.waypoint = current_;
  out.mode = mode_;
  if (state_ != ExecutorState::kRunning) return Hold(out, state_);

  // Faults first: a reading that cannot be trusted gets no command.
  const TetherState& sensed = reading.tether;
  if (!Finite(sensed) || !std::isfinite(reading.time_s)) {
    fault_reason_ = "sensor_non_finite";
    return Hold(out, ExecutorState::kFault);
  }
  const double now = reading.time_s;
  if (!has_reading_ || !Identical(sensed, last_reading_)) {
    last_reading_ = sensed;
    unchanged_since_s_ = now;
    has_reading_ = true;
  } else if (commanding_ && now - unchanged_since_s_ >= options_.frozen_time_s) {
    fault_reason_ = "sensor_frozen";
    return Hold(out, ExecutorState::kFault);
  }

  // The tether basis once per step: it gives the sensed position (Eq. 1) and the velocity
  // command's Jacobian alike.
  const model::TetherBasis basis = model::Basis(sensed);
  const Vec3 p_s = sensed.length * basis.radial;
  out.sensed_position = p_s;
  const int last = static_cast<int>(waypoints_.size()) - 1;
  // Waypoint sequencing (several at once when the UAV is already past them).
  while (Reached(p_s, current_)) {
    out.advanced = true;
    if (current_ == last) return Hold(out, ExecutorState::kCompleted);
    leg_start_ = waypoints_[current_].position;
    ++current_;
    StartWaypoint(p_s, now);
  }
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
    const double to_escape = (p_s - model::ToCartesian(escape_[current_])).norm();
    if (to_escape <= waypoints_[current_].acceptance_radius_m) {
      recovering_ = false;
      last_progress_time_s_ = now;
      best_distance_ = distance;
    } else if (to_escape < best_escape_distance_ - options_.stuck_progress_m) {
      best_escape_distance_ = to_escape;
      last_progress_time_s_ = now;
    }
  }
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
    best_escape_distance_ = (p_s - model::ToCartesian(escape_[current_])).norm();
    last_progress_time_s_ = now;
    position_.Reset();
  } else if (stalled_s >= options_.stuck_time_s) {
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
    const TetherState setpoint = recovering_ ? escape_[current_] : PositionSetpoint(p_s);
    out.rates = options_.limits.ClampEachAxis(position_.Step(setpoint, sensed, dt_s_));
  } else {
    const VelocityCommand v = ComputeVelocityCommand(sensed, basis, waypoints_[current_].position,
                                                     waypoints_[current_].speed_mps, options_.velocity);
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
