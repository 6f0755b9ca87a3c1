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
  // Readings that jitter (so not frozen) but never approach the waypoint.
  ExecutorOptions o;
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

TEST(Executor, CompositeSwitchesWithHysteresisAndDoesNotChatter) {
  // Elevation readings oscillating between the exit and enter thresholds: one switch in, none out.
  ExecutorOptions o;
  o.controller = ControllerKind::kComposite;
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
