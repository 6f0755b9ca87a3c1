// The waypoint executor: sequences waypoints (acceptance radius on the sensed position, with a
// "passed the waypoint" fallback), runs the active primitive, switches to position control near
// the singular cone in composite mode (with hysteresis), and detects the ends of a trial that are
// not completion: stuck (no progress) and fault (non-finite or frozen sensing).
//
// Step() allocates nothing and never throws; for any input its command is finite and within the
// rate limits.
#pragma once

#include <cstdint>
#include <string>

#include "tetherplan/control/position_controller.hpp"
#include "tetherplan/control/rate_limits.hpp"
#include "tetherplan/control/velocity_controller.hpp"
#include "tetherplan/control/waypoint.hpp"
#include "tetherplan/model/plant.hpp"
#include "tetherplan/model/tether_chain.hpp"

namespace tetherplan::control {

struct SingularityGuard {
  // Composite mode enters position control when the sensed elevation reaches enter_elevation_deg
  // or the horizontal radius L cos(theta) falls to enter_radius_m, and leaves it only when the
  // elevation is below exit_elevation_deg and the radius above exit_radius_m.
  double enter_elevation_deg = 75.0;
  double exit_elevation_deg = 70.0;
  double enter_radius_m = 0.3;
  double exit_radius_m = 0.4;
  // In composite mode, near the apex (the guard engaged, or a leg that comes within the guard's
  // exit thresholds: LegNearApex), position control aims at the point of the current leg this far
  // ahead of the UAV's projection onto it (capped at the waypoint) instead of at the waypoint
  // itself: the paper's finding that position control needs dense guidance, applied continuously
  // where a far waypoint would make the PD loops draw the semicircle round the reel (Fig. 10).
  // Elsewhere a position leg is the paper's primitive exactly (Eq. 3, aiming at its waypoint).
  // 0 always aims at the waypoint.
  double lookahead_m = 0.5;
};

// Near the apex, go on where going on is possible.  Localisation drift (0.1-0.2 m, the order of
// the acceptance radius) can leave the sensed position on the far side of the apex while the
// airframe is held at the elevation stop: the PD loops then push the elevation into the stop and
// the azimuth error sits at +-180 deg, and nothing moves.  After `after_s` without progress near
// the apex (the guard engaged, a leg that comes near it, or a sensed elevation at or above the
// guard's exit elevation), position control aims at an escape point instead: the waypoint's
// azimuth and length, at an elevation no higher than escape_elevation_deg, which pulls the UAV off
// the stop on the waypoint's side.  The recovery ends at the first progress towards the waypoint
// (or on reaching the escape point); `stuck` is declared only when max_attempts recoveries have
// not helped.  Not for ControllerKind::kVelocity: the paper's velocity primitive keeps its trap.
struct ApexRecovery {
  bool enabled = true;
  double after_s = 3.0;
  double escape_elevation_deg = 60.0;
  int max_attempts = 2;
};

// Whether the straight leg a -> b comes within the guard's exit thresholds (elevation at or above
// exit_elevation_deg, or horizontal radius at or below exit_radius_m), sampled every 1 cm: the
// legs the composite flies by position control (planner::AssignModes) and with its look-ahead.
bool LegNearApex(const Vec3& a, const Vec3& b, const SingularityGuard& guard);

// Plans with tether contacts (Waypoint::contacts, issue 22).  The localiser composes the chain from
// the plan's contacts: the sensed length less the length wrapped up to the virtual reel is the
// last segment's, about that reel.  Between waypoints on the same edges the contacts slide along
// them, and the reel is interpolated along the leg.  A leg on which the plan wraps (or unwraps)
// switches reels when the sensed last segment has turned this far past the line through the
// contact, towards the side the plan wraps to (or away from it), and switches back only this far
// on the other side: hysteresis against the angle sensor's noise and the localiser's drift (0.14 m
// at a few metres is 2-3 deg for seconds: 1.5 deg let a drifting flight confirm a wrap its tether
// never made, and finish believing it was at the goal).  Where the plan itself turns less at the
// leg's end, half that turn (the two reels then put the UAV nearly at the same place).  The leg's end counts as reached
// only once its switch is confirmed; a flight held short of it ends stuck, contact_unconfirmed.
struct ContactSwitching {
  double hysteresis_deg = 5.0;
};

struct ExecutorOptions {
  ControllerKind controller = ControllerKind::kComposite;
  PositionGains position;
  VelocityOptions velocity;
  RateLimits limits;
  SingularityGuard guard;
  ApexRecovery recovery;
  ContactSwitching contact;
  double control_rate_hz = 50.0;
  // Passing the plane through a waypoint normal to its leg counts as reaching it when within
  // this multiple of its acceptance radius (a gust or overshoot never makes the UAV circle back).
  double pass_radius_factor = 2.5;
  // Stuck: the distance to the current waypoint has not improved by stuck_progress_m within
  // stuck_time_s (and the apex recovery, where it applies, has not helped).
  double stuck_time_s = 8.0;
  double stuck_progress_m = 0.05;
  // Frozen sensing: bit-identical readings for this long while commanding motion.
  double frozen_time_s = 0.5;

  std::string Validate() const;
};

enum class ExecutorState { kRunning, kCompleted, kStuck, kFault };
const char* ToString(ExecutorState s);

enum class StepStatus {
  kOk,
  kDegraded,  // velocity control at or near its singularity, or a saturated command
  kHolding,   // zero rates: finished, stuck or faulted
};
const char* ToString(StepStatus s);

struct ExecutorOutput {
  TetherState rates;  // the command: finite, within the limits
  Primitive mode = Primitive::kVelocity;
  int waypoint = 0;  // index of the waypoint being flown to
  StepStatus status = StepStatus::kOk;
  bool switched = false;  // the primitive changed at this step
  bool advanced = false;  // a waypoint was reached at this step
  Vec3 sensed_position = Vec3::Zero();
};

class Executor {
 public:
  // Throws tetherplan::Error(kMalformedInput) if the options are invalid.
  explicit Executor(const ExecutorOptions& options);

  // Starts a trial on `waypoints` (copied, with per-waypoint tables: the only allocations).  An
  // empty list completes at once.  Contact plans: `edges` are the scene's contact edges the
  // waypoints' contacts index; a planned wrap or unwrap is then confirmed by the turn about its
  // edge (the plant's own test, model::WrappedTether), else by the turn the plan makes there.
  void Reset(const WaypointList& waypoints, const std::vector<model::ContactEdge>* edges = nullptr);

  // One control period: reading in, command out.
  ExecutorState Step(const model::SensorReading& reading, ExecutorOutput& out);

  ExecutorState state() const { return state_; }
  const char* fault_reason() const { return fault_reason_; }
  const ExecutorOptions& options() const { return options_; }
  int switches() const { return switches_; }
  // Apex recoveries begun in this trial.
  int recoveries() const { return recoveries_; }
  // The waypoint being flown to, and the closest the sensed position has come to it since the
  // last progress (what a `stuck` trial reports).
  int waypoint() const { return current_; }
  double closest_distance_m() const { return best_distance_; }
  // Contact plans: the virtual reel the executor believes the last segment is about, and whether
  // a stuck trial was held on a leg whose planned wrap or unwrap it never confirmed.
  const Vec3& virtual_reel() const { return reel_; }
  double wrapped_m() const { return wrapped_; }  // the length it believes wrapped up to that reel
  bool contact_unconfirmed() const { return unconfirmed_; }

 private:
  Primitive ChooseMode(const TetherState& sensed, const Vec3& p_sensed, int waypoint);
  bool Reached(const Vec3& p_sensed, int k) const;
  // The distance from p to waypoint k, or to its nearest reachable point when it is above the
  // elevation stop by less than its acceptance radius.
  double DistanceToWaypoint(const Vec3& p_sensed, int k) const;
  bool NearApex(const TetherState& sensed) const;
  TetherState PositionSetpoint(const Vec3& p_sensed) const;
  // The sensed last segment about the virtual reel, and the UAV's position from it (Eq. 1 there).
  void Localise(const TetherState& sensed, const model::TetherBasis& basis, TetherState& last, Vec3& p);
  void ResetContacts(const std::vector<model::ContactEdge>* edges);
  Vec3 EscapePoint(int k) const;
  TetherState EscapeSetpoint(int k) const;
  void StartWaypoint(const Vec3& p_sensed, double now);
  // The fly-on at a waypoint whose wrap or unwrap is not sensed (flying_on_).
  void FlyOnIfUnsensed(double distance, double now);
  // The waypoint the primitives aim at: the current one, or the next while flying on.
  int Aimed() const { return flying_on_ && !switched_chain_ ? current_ + 1 : current_; }
  ExecutorState Hold(ExecutorOutput& out, ExecutorState state);

  ExecutorOptions options_;
  double dt_s_;
  PositionController position_;
  WaypointList waypoints_;
  std::vector<TetherState> waypoint_tether_;
  std::vector<char> leg_near_apex_;  // per waypoint: the leg ending there is LegNearApex
  std::vector<TetherState> escape_;  // per waypoint: the apex recovery's escape point
  Vec3 leg_start_ = Vec3::Zero();
  int current_ = 0;
  bool guard_active_ = false;
  bool has_mode_ = false;
  Primitive mode_ = Primitive::kVelocity;
  ExecutorState state_ = ExecutorState::kRunning;
  const char* fault_reason_ = "";
  int switches_ = 0;
  // Apex recovery: active, attempts on the current waypoint, attempts in the trial, and the
  // distance to the escape point at its last progress.
  bool recovering_ = false;
  int attempts_ = 0;
  int recoveries_ = 0;
  double best_escape_distance_ = 0.0;
  // Progress (stuck) bookkeeping.
  double best_distance_ = 0.0;
  double last_progress_time_s_ = 0.0;
  // Frozen-sensor bookkeeping.
  TetherState last_reading_;
  double unchanged_since_s_ = 0.0;
  bool has_reading_ = false;
  bool commanding_ = false;
  // Contact plans: each waypoint's virtual reel and the length wrapped up to it; per leg the
  // planned wrap (+1) or unwrap (-1), its pivot's line and the side the plan turns to there.
  bool contacts_ = false;
  bool invalid_chain_ = false;
  std::vector<Vec3> reel_at_;
  std::vector<double> wrapped_at_;
  std::vector<int> transition_;
  std::vector<Vec3> switch_axis_, switch_normal_;
  std::vector<double> switch_threshold_;  // sin of the turn past the line that confirms the switch
  bool switched_chain_ = false;  // the current leg's wrap or unwrap confirmed
  // At a waypoint whose wrap or unwrap is not sensed after half the stuck time: the UAV flies on
  // towards the next waypoint, in the frame it still believes, until it is (FlyOnTarget).
  bool flying_on_ = false;
  bool unconfirmed_ = false;
  Vec3 reel_ = Vec3::Zero();
  double wrapped_ = 0.0;
};

}  // namespace tetherplan::control
