#include "tetherplan/control/executor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../model/alloc_counter.hpp"
#include "tetherplan/model/random.hpp"

namespace tetherplan::control {
namespace {

using model::kDegToRad;
using model::kPi;

model::SensorReading Reading(double t, const TetherState& q) { return {t, q}; }

WaypointList Line(const Vec3& a, const Vec3& b, Primitive mode = Primitive::kVelocity) {
  Waypoint wa, wb;
  wa.position = a;
  wb.position = b;
  wa.mode = wb.mode = mode;
  return {wa, wb};
}

TEST(Executor, CommandsAreFiniteAndWithinLimitsForAnyInput) {
  // Seeded random readings, including the apex, L = L_min, L = 0, NaN and huge values.
  model::Rng rng(99);
  for (ControllerKind kind : {ControllerKind::kComposite, ControllerKind::kPosition, ControllerKind::kVelocity}) {
    for (VelocityForm form : {VelocityForm::kPaper, VelocityForm::kDampedLeastSquares}) {
      ExecutorOptions o;
      o.controller = kind;
      o.velocity.form = form;
      Executor ex(o);
      for (int trial = 0; trial < 200; ++trial) {
        ex.Reset(Line({1.0, 1.0, 1.0}, {-1.0, 1.5, -1.0}));
        for (int k = 0; k < 50; ++k) {
          TetherState q{0.5 + 5.0 * rng.Uniform01(), (-0.5 + 1.0 * rng.Uniform01()) * kPi, 2.0 * kPi * rng.Uniform01()};
          const int special = static_cast<int>(rng.NextU64() % 8);
          if (special == 0) q.elevation = 0.5 * kPi;
          if (special == 1) q.length = 0.5;
          if (special == 2) q.length = 0.0;
          if (special == 3) q.length = 1e300;
          ExecutorOutput out;
          ex.Step(Reading(0.02 * k, q), out);
          ASSERT_TRUE(o.limits.Contains(out.rates)) << ToString(kind) << " special " << special;
        }
      }
    }
  }
}

TEST(Executor, ApexReadingIsDegradedNotHuge) {
  ExecutorOptions o;
  o.controller = ControllerKind::kVelocity;
  Executor ex(o);
  ex.Reset(Line({0.0, 1.5, 0.0}, {-1.0, 1.5, -1.0}));
  ExecutorOutput out;
  ex.Step(Reading(0.0, {1.5, 0.5 * kPi, 0.0}), out);
  EXPECT_EQ(out.status, StepStatus::kDegraded);
  EXPECT_TRUE(o.limits.Contains(out.rates));
}

TEST(Executor, EmptyPlanCompletesAtOnceWithZeroRates) {
  Executor ex{ExecutorOptions{}};
  ex.Reset({});
  ExecutorOutput out;
  EXPECT_EQ(ex.Step(Reading(0.0, {2.0, 0.3, 0.0}), out), ExecutorState::kCompleted);
  EXPECT_EQ(out.rates.length, 0.0);
}

TEST(Executor, NonFiniteReadingFaultsAndHolds) {
  Executor ex{ExecutorOptions{}};
  ex.Reset(Line({1.0, 1.0, 1.0}, {-1.0, 1.0, 1.0}));
  ExecutorOutput out;
  ex.Step(Reading(0.0, {2.0, 0.3, 0.0}), out);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ex.Step(Reading(0.02, {2.0, nan, 0.0}), out), ExecutorState::kFault);
  EXPECT_STREQ(ex.fault_reason(), "sensor_non_finite");
  EXPECT_EQ(out.status, StepStatus::kHolding);
  EXPECT_EQ(out.rates.elevation, 0.0);
  // Once faulted, it holds whatever comes next.
  EXPECT_EQ(ex.Step(Reading(0.04, {2.0, 0.3, 0.0}), out), ExecutorState::kFault);
}

TEST(Executor, FrozenReadingWhileCommandingFaults) {
  ExecutorOptions o;
  Executor ex(o);
  ex.Reset(Line({1.0, 1.0, 1.0}, {-1.0, 1.0, 1.0}));
  const TetherState q = model::ToTether({1.0, 1.0, 1.0}).state;
  ExecutorOutput out;
  ExecutorState s = ExecutorState::kRunning;
  int k = 0;
  for (; k < 100 && s == ExecutorState::kRunning; ++k) s = ex.Step(Reading(0.02 * k, q), out);
  EXPECT_EQ(s, ExecutorState::kFault);
  EXPECT_STREQ(ex.fault_reason(), "sensor_frozen");
  // Just after the frozen time, not before.
  EXPECT_NEAR(0.02 * (k - 1), o.frozen_time_s, 0.021);
}

TEST(Executor, NoProgressEndsStuck) {
  // Readings that jitter (so not frozen) but never approach the waypoint; no apex recovery.
  ExecutorOptions o;
  o.recovery.enabled = false;
  Executor ex(o);
  ex.Reset(Line({1.0, 1.0, 1.0}, {-1.0, 1.0, -1.0}));
  model::Rng rng(3);
  ExecutorOutput out;
  ExecutorState s = ExecutorState::kRunning;
  double t = 0;
  for (int k = 0; k < 2000 && s == ExecutorState::kRunning; ++k) {
    t = 0.02 * k;
    s = ex.Step(Reading(t, {1.732 + 0.001 * rng.StandardNormal(), 0.6155, 0.785}), out);
  }
  EXPECT_EQ(s, ExecutorState::kStuck);
  EXPECT_NEAR(t, o.stuck_time_s, 0.05);
}

// A contact plan whose leg wraps round an edge: while the sensed tether stays on the near side of
// the line through the contact the wrap is not confirmed, the leg's end is not reached, and the
// flight ends stuck with contact_unconfirmed; past the line (a sensed direction turned beyond it)
// the executor flies about the contact, its sensed position the contact plus the last segment.
TEST(Executor, AWrapNotConfirmedHoldsAndSaysSoAndAConfirmedOneFliesAboutTheContact) {
  ExecutorOptions o;
  o.recovery.enabled = false;
  WaypointList plan = Line({2.0, 1.0, 2.0}, {0.2, 1.0, 4.0});
  const Vec3 contact(0.5, 0.5, 2.5);
  plan[1].contacts = {{0, contact}};
  const std::vector<model::ContactEdge> edges = {{Vec3(0.5, 0.0, 2.5), Vec3(0.5, 3.0, 2.5)}};
  {
    Executor ex(o);
    ex.Reset(plan, &edges);
    model::Rng rng(3);
    ExecutorOutput out;
    ExecutorState s = ExecutorState::kRunning;
    const model::TetherState held = model::ToTether(Vec3(2.0, 1.0, 2.0)).state;  // the start: not past the line
    for (int k = 0; k < 2000 && s == ExecutorState::kRunning; ++k)
      s = ex.Step(Reading(0.02 * k, {held.length + 0.001 * rng.StandardNormal(), held.elevation, held.azimuth}), out);
    EXPECT_EQ(s, ExecutorState::kStuck);
    EXPECT_TRUE(ex.contact_unconfirmed());
  }
  {
    // The UAV at the leg's end, its tether wrapped: the reading is the chain's length and the
    // last segment's direction; the executor takes the contact as its reel and is there.
    Executor ex(o);
    ex.Reset(plan, &edges);
    ExecutorOutput out;
    const Vec3 uav(0.2, 1.0, 4.0);
    const model::TetherState last = model::ToTether(uav - contact).state;
    const model::TetherState reading{contact.norm() + last.length, last.elevation, last.azimuth};
    EXPECT_EQ(ex.Step(Reading(0.0, model::ToTether(Vec3(2.0, 1.0, 2.0)).state), out), ExecutorState::kRunning);
    EXPECT_EQ(out.waypoint, 1);  // the start reached: on the leg that wraps
    const ExecutorState s = ex.Step(Reading(0.02, reading), out);
    EXPECT_EQ(s, ExecutorState::kCompleted);
    EXPECT_NEAR((out.sensed_position - uav).norm(), 0.0, 1e-9);
    EXPECT_FALSE(ex.contact_unconfirmed());
  }
}

TEST(Executor, CompositeSwitchesWithHysteresisAndDoesNotChatter) {
  // Elevation readings oscillating between the exit and enter thresholds: one switch in, none out.
  // (No progress either, which would start the apex recovery: off, to see the guard alone.)
  ExecutorOptions o;
  o.controller = ControllerKind::kComposite;
  o.recovery.enabled = false;
  Executor ex(o);
  ex.Reset(Line({2.0, 1.0, 0.0}, {-2.0, 1.0, 0.0}));
  ExecutorOutput out;
  int switches = 0;
  const double mid = 0.5 * (o.guard.enter_elevation_deg + o.guard.exit_elevation_deg);
  for (int k = 0; k < 200; ++k) {
    const double el = (k < 10 ? 40.0 : (k == 10 ? o.guard.enter_elevation_deg : mid + 2.0 * std::sin(0.7 * k)));
    ex.Step(Reading(0.02 * k, {3.0, el * kDegToRad, 1.0 + 0.001 * k}), out);
    switches += out.switched ? 1 : 0;
    if (k >= 10) {
      ASSERT_EQ(out.mode, Primitive::kPosition) << k;
    }
  }
  EXPECT_EQ(switches, 1);
  // Below the exit threshold it switches back, once.
  ex.Step(Reading(4.02, {3.0, (o.guard.exit_elevation_deg - 1.0) * kDegToRad, 1.3}), out);
  EXPECT_TRUE(out.switched);
  EXPECT_EQ(out.mode, Primitive::kVelocity);
}

// Issue 21: a composite velocity leg the plan marks unguarded is flown by velocity control through
// the apex, as the paper's velocity control flies it; the next, guarded leg has the guard again.
TEST(Executor, AnUnguardedCompositeLegKeepsVelocityControlAtTheApex) {
  ExecutorOptions o;
  o.controller = ControllerKind::kComposite;
  o.recovery.enabled = false;
  Executor ex(o);
  WaypointList plan = Line({2.0, 1.0, 0.0}, {-2.0, 1.0, 0.0});
  for (Waypoint& w : plan) w.guarded = false;
  ex.Reset(plan);
  ExecutorOutput out;
  for (int k = 0; k < 50; ++k) {
    ex.Step(Reading(0.02 * k, {3.0, (k < 10 ? 40.0 : 80.0) * kDegToRad, 1.0 + 0.001 * k}), out);
    ASSERT_EQ(out.mode, Primitive::kVelocity) << k;
    EXPECT_FALSE(out.switched);
  }
  for (Waypoint& w : plan) w.guarded = true;
  ex.Reset(plan);
  ex.Step(Reading(0.0, {3.0, 40.0 * kDegToRad, 1.0}), out);
  ex.Step(Reading(0.02, {3.0, 80.0 * kDegToRad, 1.0}), out);
  EXPECT_EQ(out.mode, Primitive::kPosition);
}

// Issue 9: held near the apex without progress, position control aims at the escape point (the
// waypoint's azimuth, at most escape_elevation_deg) for max_attempts attempts before `stuck`.
TEST(Executor, ApexRecoveryAimsAtTheEscapePointBeforeStuck) {
  for (ControllerKind kind : {ControllerKind::kComposite, ControllerKind::kPosition, ControllerKind::kVelocity}) {
    ExecutorOptions o;
    o.controller = kind;
    Executor ex(o);
    // The waypoint beyond the apex at azimuth -135 deg; the readings sit on the far side, at 80 deg.
    ex.Reset(Line({0.0, 1.5, 0.0}, {-0.6, 1.5, -0.6}, Primitive::kPosition));
    model::Rng rng(5);
    ExecutorOutput out;
    ExecutorState s = ExecutorState::kRunning;
    double t = 0.0, first_recovery = -1.0;
    for (int k = 0; k < 5000 && s == ExecutorState::kRunning; ++k) {
      t = 0.02 * k;
      const int before = ex.recoveries();
      s = ex.Step(Reading(t, {1.6 + 0.001 * rng.StandardNormal(), 80.0 * kDegToRad, 0.25 * kPi}), out);
      if (ex.recoveries() > before && first_recovery < 0.0) first_recovery = t;
      if (ex.recoveries() > 0 && s == ExecutorState::kRunning) {
        // Recovering: position control, the elevation driven down (off the stop), the azimuth
        // turned towards -135 deg.
        ASSERT_EQ(out.mode, Primitive::kPosition) << t;
      }
    }
    EXPECT_EQ(s, ExecutorState::kStuck) << ToString(kind);
    if (kind == ControllerKind::kVelocity) {
      // The paper's velocity primitive keeps its trap: stuck after stuck_time_s, no recovery.
      EXPECT_EQ(ex.recoveries(), 0);
      EXPECT_NEAR(t, o.stuck_time_s, 0.05);
      continue;
    }
    EXPECT_EQ(ex.recoveries(), o.recovery.max_attempts) << ToString(kind);
    EXPECT_NEAR(first_recovery, o.recovery.after_s, 0.05) << ToString(kind);
    EXPECT_NEAR(t, o.recovery.after_s + o.recovery.max_attempts * o.stuck_time_s, 0.1) << ToString(kind);
  }
}

TEST(Executor, ApexRecoveryCommandsTowardsTheWaypointsSide) {
  ExecutorOptions o;
  o.controller = ControllerKind::kComposite;
  Executor ex(o);
  ex.Reset(Line({0.0, 1.5, 0.0}, {-0.6, 1.5, -0.6}, Primitive::kPosition));
  ExecutorOutput out;
  for (int k = 0; k * 0.02 <= o.recovery.after_s + 0.5; ++k)
    ex.Step(Reading(0.02 * k, {1.6 + 1e-4 * (k % 2), 80.0 * kDegToRad, 0.25 * kPi}), out);
  ASSERT_EQ(ex.recoveries(), 1);
  EXPECT_LT(out.rates.elevation, 0.0);  // off the stop, down towards 60 deg
  EXPECT_NE(out.rates.azimuth, 0.0);
}

// A waypoint above the plant's elevation stop by less than its acceptance radius is reached at its
// nearest reachable point: here 0.31 m from the waypoint over the reel, 0.05 m from the point at
// the stop on the UAV's side.
TEST(Executor, WaypointAboveTheElevationStopIsReachedAtTheStop) {
  Waypoint a, b;
  a.position = {2.0, 1.0, 0.0};
  b.position = {0.0, 3.0, 0.0};
  b.acceptance_radius_m = 0.3;
  for (double stop_deg : {85.0, 89.9}) {
    ExecutorOptions o;
    o.limits.max_elevation_deg = stop_deg;
    Executor ex(o);
    ex.Reset({a, b});
    ExecutorOutput out;
    ex.Step(Reading(0.0, model::ToTether(a.position).state), out);
    const ExecutorState s = ex.Step(Reading(0.02, {3.0, 84.0 * kDegToRad, 0.0}), out);
    // With the stop at 85 deg the waypoint counts as reached; with it at 89.9 deg it is reachable
    // and 0.31 m > 0.3 m is not enough.
    EXPECT_EQ(s, stop_deg == 85.0 ? ExecutorState::kCompleted : ExecutorState::kRunning) << stop_deg;
  }
  // Above the stop by more than its acceptance radius: only the waypoint itself counts.
  ExecutorOptions o;
  o.limits.max_elevation_deg = 70.0;
  Executor ex(o);
  ex.Reset({a, b});
  ExecutorOutput out;
  ex.Step(Reading(0.0, model::ToTether(a.position).state), out);
  EXPECT_EQ(ex.Step(Reading(0.02, {3.0, 70.0 * kDegToRad, 0.0}), out), ExecutorState::kRunning);
}

TEST(Executor, PassingThePlaneAdvancesWithoutCirclingBack) {
  Waypoint a, b, c;
  a.position = {0.0, 1.0, 2.0};
  b.position = {1.0, 1.0, 2.0};
  c.position = {2.0, 1.0, 2.0};
  Executor ex{ExecutorOptions{}};
  ex.Reset({a, b, c});
  ExecutorOutput out;
  ex.Step(Reading(0.0, model::ToTether(a.position).state), out);
  EXPECT_EQ(out.waypoint, 1);
  // 0.6 m beyond b along the leg, 0.3 m off it: outside the 0.4 m radius but past the plane.
  ex.Step(Reading(0.02, model::ToTether({1.5, 1.3, 2.0}).state), out);
  EXPECT_EQ(out.waypoint, 2);
  EXPECT_TRUE(out.advanced);
}

TEST(Executor, LastWaypointNeedsAcceptance) {
  Executor ex{ExecutorOptions{}};
  ex.Reset(Line({0.0, 1.0, 2.0}, {1.0, 1.0, 2.0}));
  ExecutorOutput out;
  ex.Step(Reading(0.0, model::ToTether({0.0, 1.0, 2.0}).state), out);
  // Beyond the end (past its plane) but outside the radius: still running.
  EXPECT_EQ(ex.Step(Reading(0.02, model::ToTether({1.5, 1.0, 2.0}).state), out), ExecutorState::kRunning);
  EXPECT_EQ(ex.Step(Reading(0.04, model::ToTether({1.3, 1.0, 2.0}).state), out), ExecutorState::kCompleted);
}

TEST(Executor, StepAllocatesNothing) {
  Executor ex{ExecutorOptions{}};
  ex.Reset(Line({1.0, 1.0, 1.0}, {-1.0, 1.5, -1.0}));
  ExecutorOutput out;
  const std::size_t before = tetherplan::testing::AllocationCount();
  for (int k = 0; k < 1000; ++k) ex.Step(Reading(0.02 * k, {1.8, 0.6 + 0.0001 * k, 0.78}), out);
  EXPECT_EQ(tetherplan::testing::AllocationCount(), before);
}

TEST(ExecutorOptions, DefaultsValidAndBadValuesNamed) {
  EXPECT_EQ(ExecutorOptions{}.Validate(), "");
  ExecutorOptions o;
  o.guard.exit_elevation_deg = 80.0;
  EXPECT_NE(o.Validate().find("guard.exit_elevation_deg = 80"), std::string::npos);
  o = ExecutorOptions{};
  o.control_rate_hz = 0.0;
  EXPECT_NE(o.Validate().find("control_rate_hz = 0"), std::string::npos);
}

}  // namespace
}  // namespace tetherplan::control

namespace tetherplan::control {
namespace {

// LegNearApex as it was written before its trigonometry-free filter: every 1 cm sample through
// Eq. 2.  The filter must never change an answer.
bool LegNearApexByEq2(const Vec3& a, const Vec3& b, const SingularityGuard& guard) {
  const int samples = 1 + static_cast<int>((b - a).norm() / 0.01);
  for (int k = 0; k <= samples; ++k) {
    const model::TetherState q = model::ToTether(a + (b - a) * (static_cast<double>(k) / samples)).state;
    if (q.elevation * model::kRadToDeg >= guard.exit_elevation_deg ||
        q.length * std::cos(q.elevation) <= guard.exit_radius_m)
      return true;
  }
  return false;
}

TEST(LegNearApex, TheFilterNeverChangesTheAnswer) {
  model::Rng rng(23);
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); };
  int near = 0, far = 0;
  for (int k = 0; k < 4000; ++k) {
    SingularityGuard guard;
    guard.exit_elevation_deg = k % 7 == 0 ? 90.0 : u(40.0, 89.0);
    guard.exit_radius_m = k % 11 == 0 ? 0.0 : u(0.0, 1.0);
    const Vec3 a(u(-3, 3), u(-0.5, 4), u(-3, 3));
    Vec3 b(u(-3, 3), u(-0.5, 4), u(-3, 3));
    if (k % 5 == 0 && guard.exit_elevation_deg < 89.0) {
      // An end exactly on the elevation limit (short of the vertical: a leg stays within the
      // tether's tens of metres), or exactly at the radius limit.
      const double h = std::hypot(b.x(), b.z());
      b.y() = h * std::tan(guard.exit_elevation_deg * model::kDegToRad);
    } else if (k % 5 == 1) {
      const double h = std::hypot(b.x(), b.z());
      if (h > 0.0) b = Vec3(b.x() * guard.exit_radius_m / h, b.y(), b.z() * guard.exit_radius_m / h);
    }
    const bool expected = LegNearApexByEq2(a, b, guard);
    ASSERT_EQ(LegNearApex(a, b, guard), expected) << k;
    (expected ? near : far) += 1;
  }
  EXPECT_GT(near, 500);
  EXPECT_GT(far, 500);
}

}  // namespace
}  // namespace tetherplan::control
