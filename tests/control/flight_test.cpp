// Closed-loop flights in the plant.
#include "tetherplan/control/flight.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Geometry>

#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"

namespace tetherplan::control {
namespace {

using model::kDegToRad;

WaypointList Waypoints(const model::Polyline& points, Primitive mode = Primitive::kVelocity) {
  WaypointList out;
  for (const auto& p : points) {
    Waypoint w;
    w.position = p;
    w.mode = mode;
    out.push_back(w);
  }
  return out;
}

FlightOptions With(ControllerKind kind) {
  FlightOptions o;
  o.executor.controller = kind;
  return o;
}

// The plant without wind, noise or drift: its flights are exactly repeatable and symmetric.
model::PlantParams QuietPlant() {
  model::PlantParams p;
  p.gust_std_mps = 0.0;
  p.localisation_drift_std_m = 0.0;
  p.direction_noise_std_deg = 0.0;
  p.length_noise_std_m = 0.0;
  return p;
}

const model::Polyline kPath1{{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}};

TEST(Flight, EachPrimitiveFliesThePapersPath1) {
  for (ControllerKind kind : {ControllerKind::kPosition, ControllerKind::kVelocity, ControllerKind::kComposite}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const FlightRecord r = Fly(Waypoints(kPath1), model::PlantParams{}, With(kind), seed);
      EXPECT_EQ(r.status, TrialStatus::kCompleted) << ToString(kind) << " seed " << seed;
      // The flight ends within the acceptance radius (plus the localisation error) of the end.
      EXPECT_LT((r.samples.back().position - kPath1.back()).norm(), 0.4 + 0.6) << ToString(kind);
      // On the three corners alone position control arcs (the paper's Fig. 6), up to ~0.7 m;
      // the coordinated primitives stay near the line.
      const TrialMetrics m = EvaluateTrial(0, r, kPath1, 0.01);
      EXPECT_LT(m.cross_track_error_mean_m, kind == ControllerKind::kPosition ? 1.0 : 0.35) << ToString(kind);
    }
  }
}

TEST(Flight, LogsGroundTruthAt120Hz) {
  const FlightRecord r = Fly(Waypoints(kPath1), model::PlantParams{}, With(ControllerKind::kVelocity), 1);
  ASSERT_GT(r.samples.size(), 100u);
  for (std::size_t i = 1; i < r.samples.size(); ++i)
    ASSERT_NEAR(r.samples[i].t_s - r.samples[i - 1].t_s, 1.0 / 120.0, 1e-9);
  EXPECT_NEAR(static_cast<double>(r.samples.size()) / r.time_s, 120.0, 2.0);
}

TEST(Flight, PositionControlArcsBetweenEqualLengthWaypoints) {
  // The paper's Fig. 6: two waypoints of equal tether length, so the PD loops leave L alone and
  // the UAV swings along the sphere instead of the chord.
  const model::PlantParams quiet = QuietPlant();
  const model::Polyline leg{{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}};
  const FlightRecord pos = Fly(Waypoints(leg), quiet, With(ControllerKind::kPosition), 1);
  const FlightRecord vel = Fly(Waypoints(leg), quiet, With(ControllerKind::kVelocity), 1);
  double pos_length_span = 0, pos_max_dev = 0, vel_max_dev = 0;
  for (const auto& s : pos.samples) {
    pos_length_span = std::max(pos_length_span, std::abs(s.tether.length - pos.samples.front().tether.length));
    pos_max_dev = std::max(pos_max_dev, model::DistanceToPolyline(s.position, leg));
  }
  for (const auto& s : vel.samples) vel_max_dev = std::max(vel_max_dev, model::DistanceToPolyline(s.position, leg));
  EXPECT_LT(pos_length_span, 0.01);  // the length hardly moves
  // The chord's midpoint is 2.12 m from the reel, the arc's 2.35 m: a 0.2 m bulge or more.
  EXPECT_GT(pos_max_dev, 0.15);
  EXPECT_LT(vel_max_dev, 0.08);
  EXPECT_GT(pos_max_dev, 2.0 * vel_max_dev);
}

TEST(Flight, LegAcrossAzimuthPiTakesTheShortWay) {
  // From azimuth 170 deg to -170 deg, behind the reel (-z): the short way is 20 deg across +-pi.
  const double L = 2.5, el = 20.0 * kDegToRad;
  const model::Polyline leg{model::ToCartesian({L, el, 170.0 * kDegToRad}),
                            model::ToCartesian({L, el, -170.0 * kDegToRad})};
  for (ControllerKind kind : {ControllerKind::kPosition, ControllerKind::kVelocity}) {
    const FlightRecord r = Fly(Waypoints(leg), model::PlantParams{}, With(kind), 2);
    EXPECT_EQ(r.status, TrialStatus::kCompleted) << ToString(kind);
    for (const auto& s : r.samples) ASSERT_GT(std::abs(s.tether.azimuth), 150.0 * kDegToRad) << ToString(kind);
    EXPECT_LT(r.time_s, 10.0) << ToString(kind);
  }
}

TEST(Flight, CompositeGrazingTheConeSwitchesOnceInAndOnceOut) {
  // A straight leg at 1.5 m height passing 0.30 m from the vertical axis, 4 cm outside the 10 deg
  // cone: the elevation peaks at 78.7 deg, past the guard's 75 deg entry by enough that a gust
  // cannot push the flight clear of it, with the sensor noise and gusts on top.  The
  // hysteresis must give one switch in and one out, not a chatter.  (The slow localisation drift
  // is off: it shifts the whole sensed line by up to 0.3 m, so the leg would not graze at all.)
  const model::Polyline leg{{-2.0, 1.5, 0.30}, {2.0, 1.5, 0.30}};
  model::PlantParams plant;
  plant.localisation_drift_std_m = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const FlightRecord r = Fly(Waypoints(leg), plant, With(ControllerKind::kComposite), seed);
    EXPECT_EQ(r.status, TrialStatus::kCompleted) << seed;
    EXPECT_GE(r.switches.size(), 1u) << "seed " << seed << ": the guard never engaged, the test proves nothing";
    EXPECT_LE(r.switches.size(), 2u) << "seed " << seed;
  }
}

TEST(Flight, RotatingTheSceneAboutTheReelChangesNothing) {
  // Without noise the plant and controllers are symmetric about the vertical axis: the same leg
  // rotated so that it crosses azimuth +-pi flies the same flight, rotated.
  const model::PlantParams quiet = QuietPlant();
  const model::Polyline leg{{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}};
  for (ControllerKind kind : {ControllerKind::kPosition, ControllerKind::kVelocity}) {
    const FlightRecord base = Fly(Waypoints(leg), quiet, With(kind), 1);
    const TrialMetrics mb = EvaluateTrial(0, base, leg, 0.01);
    for (double deg : {90.0, 180.0, -135.0}) {
      const Eigen::AngleAxisd rot(deg * kDegToRad, model::Vec3::UnitY());
      const model::Polyline turned{rot * leg[0], rot * leg[1]};
      const FlightRecord r = Fly(Waypoints(turned), quiet, With(kind), 1);
      const TrialMetrics m = EvaluateTrial(0, r, turned, 0.01);
      EXPECT_EQ(r.status, TrialStatus::kCompleted) << ToString(kind) << " " << deg;
      EXPECT_NEAR(m.cross_track_error_mean_m, mb.cross_track_error_mean_m, 1e-6) << ToString(kind) << " " << deg;
      EXPECT_NEAR(m.time_s, mb.time_s, 1e-9) << ToString(kind) << " " << deg;
      EXPECT_LE((r.samples.back().position - rot * base.samples.back().position).norm(), 1e-6);
    }
  }
}

// A position leg of the composite away from the apex is the paper's primitive exactly (it aims at
// its waypoint, Eq. 3): the optimiser's position legs fly as the position controller does.  Near
// the apex the composite keeps its look-ahead, or a two-waypoint leg over the reel would draw the
// semicircle (Fig. 10).
TEST(Flight, CompositePositionLegsAwayFromTheApexAreThePapersPositionControl) {
  const model::Polyline path{{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}};
  const FlightRecord composite = Fly(Waypoints(path, Primitive::kPosition), model::PlantParams{},
                                     With(ControllerKind::kComposite), 9);
  const FlightRecord position = Fly(Waypoints(path, Primitive::kPosition), model::PlantParams{},
                                    With(ControllerKind::kPosition), 9);
  ASSERT_EQ(composite.samples.size(), position.samples.size());
  for (std::size_t k = 0; k < composite.samples.size(); ++k)
    ASSERT_EQ(composite.samples[k].position, position.samples[k].position) << "sample " << k;
  // Over the reel the composite's position legs still follow the line (no semicircle).
  const model::Polyline over{{1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}};
  const FlightRecord apex = Fly(Waypoints(over, Primitive::kPosition), QuietPlant(), With(ControllerKind::kComposite), 1);
  const FlightRecord arc = Fly(Waypoints(over, Primitive::kPosition), QuietPlant(), With(ControllerKind::kPosition), 1);
  EXPECT_LT(ComputeCrossTrackError(TruthTrajectory(apex), over).mean_m, 0.25);
  EXPECT_GT(ComputeCrossTrackError(TruthTrajectory(arc), over).mean_m, 0.6);
}

TEST(Flight, SameSeedSameRecord) {
  const auto a = Fly(Waypoints(kPath1), model::PlantParams{}, With(ControllerKind::kComposite), 5);
  const auto b = Fly(Waypoints(kPath1), model::PlantParams{}, With(ControllerKind::kComposite), 5);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(std::memcmp(a.samples[i].position.data(), b.samples[i].position.data(), 3 * sizeof(double)), 0);
    ASSERT_EQ(a.samples[i].waypoint, b.samples[i].waypoint);
  }
}

// FlyInto reuses a record's sample storage (a batch's flights would otherwise page-fault megabytes
// each): whatever the record held before, from a longer flight of another plan, its fields are
// those of a fresh flight.
TEST(Flight, FlyIntoAUsedRecordIsAFreshFlight) {
  const WaypointList path = Waypoints(kPath1);
  FlightRecord reused = Fly(Waypoints({{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}, {-1.5, 1.0, -1.5}}),
                            model::PlantParams{}, With(ControllerKind::kComposite), 9);
  reused.fault = "left over";
  reused.switches.push_back({});
  const std::size_t longer = reused.samples.size();
  FlyInto(path, model::PlantParams{}, With(ControllerKind::kComposite), 5, reused);
  const FlightRecord fresh = Fly(path, model::PlantParams{}, With(ControllerKind::kComposite), 5);
  ASSERT_LT(fresh.samples.size(), longer);
  ASSERT_EQ(reused.samples.size(), fresh.samples.size());
  for (std::size_t i = 0; i < fresh.samples.size(); ++i) {
    ASSERT_EQ(std::memcmp(reused.samples[i].position.data(), fresh.samples[i].position.data(), 3 * sizeof(double)), 0);
    ASSERT_EQ(reused.samples[i].waypoint, fresh.samples[i].waypoint);
  }
  EXPECT_EQ(reused.status, fresh.status);
  EXPECT_EQ(reused.fault, fresh.fault);
  EXPECT_EQ(reused.switches.size(), fresh.switches.size());
  EXPECT_EQ(reused.control_steps, fresh.control_steps);
  EXPECT_EQ(reused.time_s, fresh.time_s);
}

// A batch makes each plan's executor once and flies a copy of it each time (PreparedExecutor): the
// same flights as FlyInto making its own, bit for bit, one after another from the one executor
// (a copy carries nothing of the flights before it), in either controller.
TEST(Flight, AFlightFromAPreparedExecutorIsTheFlightFlyIntoMakes) {
  const WaypointList path = Waypoints(kPath1);
  for (ControllerKind kind : {ControllerKind::kComposite, ControllerKind::kPosition}) {
    const FlightOptions options = With(kind);
    const Executor prepared = PreparedExecutor(path, options);
    for (std::uint64_t seed : {3u, 4u, 5u}) {
      FlightRecord from_prepared;
      FlyInto(prepared, path, model::PlantParams{}, options, seed, from_prepared);
      const FlightRecord own = Fly(path, model::PlantParams{}, options, seed);
      ASSERT_EQ(from_prepared.samples.size(), own.samples.size());
      for (std::size_t i = 0; i < own.samples.size(); ++i)
        ASSERT_EQ(
            std::memcmp(from_prepared.samples[i].position.data(), own.samples[i].position.data(), 3 * sizeof(double)),
            0);
      EXPECT_EQ(from_prepared.status, own.status);
      EXPECT_EQ(from_prepared.switches.size(), own.switches.size());
      EXPECT_EQ(from_prepared.control_steps, own.control_steps);
    }
  }
  FlightOptions bad = With(ControllerKind::kComposite);
  bad.log_rate_hz = 0.0;
  EXPECT_THROW(PreparedExecutor(path, bad), tetherplan::Error);
}

TEST(Flight, SensorFaultEndsTheTrialWithANamedStatus) {
  model::PlantParams p;
  p.sensor_fault = model::SensorFault::kNonFinite;
  p.sensor_fault_time_s = 2.0;
  const FlightRecord r = Fly(Waypoints(kPath1), p, With(ControllerKind::kComposite), 1);
  EXPECT_EQ(r.status, TrialStatus::kFault);
  EXPECT_EQ(r.fault, "sensor_non_finite");
  EXPECT_NEAR(r.time_s, 2.0, 0.03);
  p.sensor_fault = model::SensorFault::kFrozen;
  const FlightRecord f = Fly(Waypoints(kPath1), p, With(ControllerKind::kComposite), 1);
  EXPECT_EQ(f.status, TrialStatus::kFault);
  EXPECT_EQ(f.fault, "sensor_frozen");
}

TEST(Flight, UnreachableWaypointEndsStuckNotForever) {
  // A waypoint straight above the reel, so high that the 85 deg elevation limit keeps the UAV
  // 0.87 m from it: velocity control crawls at the cone's rim and the trial ends stuck.
  const model::Polyline apex{{0.5, 3.0, 0.5}, {0.0, 10.0, 0.0}};
  FlightOptions o = With(ControllerKind::kVelocity);
  const FlightRecord r = Fly(Waypoints(apex), model::PlantParams{}, o, 1);
  EXPECT_EQ(r.status, TrialStatus::kStuck);
  EXPECT_LE(r.time_s, r.time_limit_s + 0.05);
  // The status says which waypoint and why (issue 9: "its message says which waypoint and why").
  EXPECT_NE(r.fault.find("waypoint 1 (0, 10, 0): no closer than"), std::string::npos) << r.fault;
  EXPECT_NE(r.fault.find("(the plant's elevation stop)"), std::string::npos) << r.fault;
}

TEST(Flight, MonteCarloThousandFlightsNoLimitViolationNoNaN) {
  // Wind, noise and drift over 1000 seeded flights of random short legs.
  model::Rng rng(2026);
  model::PlantParams plant;
  plant.gust_std_mps = 0.15;
  plant.max_length_m = 6.0;
  int completed = 0;
  for (int i = 0; i < 1000; ++i) {
    auto random_point = [&] {
      return model::ToCartesian({1.0 + 4.5 * rng.Uniform01(), (5.0 + 70.0 * rng.Uniform01()) * kDegToRad,
                                 model::WrapAngle(6.283 * rng.Uniform01())});
    };
    const model::Polyline leg{random_point(), random_point()};
    const ControllerKind kind = static_cast<ControllerKind>(i % 3);
    const FlightRecord r = Fly(Waypoints(leg), plant, With(kind), static_cast<std::uint64_t>(i));
    for (const auto& s : r.samples) {
      ASSERT_TRUE(s.position.allFinite()) << i;
      ASSERT_TRUE(std::isfinite(s.command.length) && std::isfinite(s.command.azimuth)) << i;
      ASSERT_LE(s.tether.length, plant.max_length_m) << i;
      ASSERT_GE(s.tether.length, plant.min_length_m) << i;
    }
    ASSERT_TRUE(r.status == TrialStatus::kCompleted || r.status == TrialStatus::kStuck ||
                r.status == TrialStatus::kTimeout || r.status == TrialStatus::kFault);
    completed += r.completed() ? 1 : 0;
  }
  // Not a tuning target: most random legs must simply be flyable.
  EXPECT_GT(completed, 900);
}

}  // namespace
}  // namespace tetherplan::control
