// The dynamic plant: its equilibrium, its responses against the lags chosen, the tether's
// constraint, slack and re-tensioning, the integrator's energy drift, determinism, no NaN.
#include "tetherplan/model/dynamic_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "alloc_counter.hpp"
#include "same_flight.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/tether_chain.hpp"

namespace tetherplan::model {
namespace {

PlantParams Dynamic() {
  PlantParams p;
  p.model = PlantModel::kDynamic;
  return p;
}

// No gusts, no sensing noise, no drift: the physics and the controller alone.
PlantParams QuietDynamic() {
  PlantParams p = Dynamic();
  p.gust_std_mps = 0.0;
  p.length_noise_std_m = 0.0;
  p.direction_noise_std_deg = 0.0;
  p.localisation_drift_std_m = 0.0;
  p.dynamic.accel_noise_std_mps2 = 0.0;
  p.dynamic.tension_noise_std_n = 0.0;
  return p;
}

void StepFor(DynamicPlant& plant, double seconds) { plant.AdvanceTo(plant.time_s() + seconds); }

// Commanded still for `seconds`: the drum has wound in what slack there was, and the tether is
// taut at the reel's tension.
void ExpectHeldTautAtTheReelsTension(DynamicPlant& plant, const PlantParams& params, double seconds) {
  plant.Command({0.0, 0.0, 0.0});
  StepFor(plant, seconds);
  EXPECT_FALSE(plant.slack());
  EXPECT_NEAR(plant.tension_n(), params.dynamic.reel_tension_n, 0.2);
}

TEST(DynamicPlant, HoversInEquilibriumThrustBalancingWeightAndTension) {
  const PlantParams params = QuietDynamic();
  DynamicPlant plant{params};
  const TetherState start{3.0, 0.6, 0.4};
  plant.Reset(start, 1);
  const Vec3 p0 = plant.Position();
  StepFor(plant, 20.0);
  EXPECT_LT((plant.Position() - p0).norm(), 1e-6) << "no drift without wind";
  EXPECT_LT(plant.velocity_mps().norm(), 1e-6);
  EXPECT_NEAR(plant.tension_n(), params.dynamic.reel_tension_n, 1e-6);
  EXPECT_NEAR(plant.reel_speed_mps(), 0.0, 1e-9);
  // Thrust = weight + half the tether's weight + the tension along the chord.
  const DynamicParams& d = params.dynamic;
  const Vec3 e = plant.Position().normalized();
  const Vec3 expected = (d.mass_kg * kGravity + 0.5 * d.tether_mass_kg_per_m * kGravity * 3.0) * Vec3::UnitY() +
                        d.reel_tension_n * e;
  EXPECT_LT((plant.thrust_n() - expected).norm(), 1e-5);
}

TEST(DynamicPlant, AMeanWindIsHeldByTheVelocityLoopsIntegrator) {
  PlantParams params = QuietDynamic();
  params.dynamic.mean_wind_east_mps = 3.0;
  DynamicPlant plant{params};
  plant.Reset({3.0, 0.6, 0.0}, 1);
  const Vec3 p0 = plant.Position();
  StepFor(plant, 30.0);
  // Blown downwind until the integrator holds the drag (0.5 rho CdA v^2 = 0.22 N): the flight
  // controller holds velocity, not position (that is the executor's), so it stops downwind.
  EXPECT_LT(plant.velocity_mps().norm(), 0.001);
  EXPECT_LT((plant.Position() - p0).norm(), 0.5);
  EXPECT_GT(plant.Position().x(), 0.05) << "blown east";
  // The thrust leans into the wind by the drag, besides cancelling the tension along the chord.
  const double drag = 0.5 * kAirDensity * params.dynamic.drag_area_m2 * 9.0;
  const Vec3 e = plant.Position().normalized();
  EXPECT_NEAR(plant.thrust_n().x() - plant.tension_n() * e.x(), -drag, 0.01);
}

TEST(DynamicPlant, TangentialStepFollowsTheCascadesLags) {
  const PlantParams params = QuietDynamic();
  DynamicPlant plant{params};
  plant.Reset({3.0, 0.5, 0.0}, 1);
  plant.Command({0.0, 0.1, 0.0});  // 0.3 m/s along e_theta at L = 3 m
  const double target = 0.3;
  double t63 = -1.0;
  for (int i = 0; i < 4000; ++i) {
    plant.Step();
    const double speed = plant.velocity_mps().norm();
    if (t63 < 0.0 && speed >= (1.0 - std::exp(-1.0)) * target) t63 = plant.time_s();
  }
  // A first-order velocity loop (1 / 3 s^-1 = 0.33 s) behind the attitude (0.1 s) and motor
  // (0.03 s) lags and the 10 ms controller period: the 63 % time is their sum, within a margin.
  EXPECT_GT(t63, 0.3);
  EXPECT_LT(t63, 0.65);
  EXPECT_NEAR(plant.velocity_mps().norm(), target, 0.02);  // the PI loop overshoots by about 6 %
  // Along the tether's elevation direction, not the chord.  The reel holds tension, not length,
  // and the centripetal acceleration of the arc is the velocity loop's to make, from a radial
  // velocity error that the integrator removes slowly: the chord grows by about 1 cm/s.
  EXPECT_NEAR(plant.Tether().length, 3.0, 0.06);
}

TEST(DynamicPlant, TheReelPaysOutAndWindsInAtItsBoundedSpeedAndAcceleration) {
  const PlantParams params = QuietDynamic();
  DynamicPlant plant{params};
  plant.Reset({3.0, 0.5, 0.0}, 1);
  plant.Command({5.0, 0.0, 0.0});  // beyond the limit: the FC clamps it to max_length_rate_mps
  double previous = plant.reel_speed_mps();
  for (int i = 0; i < 5000; ++i) {
    plant.Step();
    ASSERT_LE(std::abs(plant.reel_speed_mps()), params.max_length_rate_mps + 1e-12);
    ASSERT_LE(std::abs(plant.reel_speed_mps() - previous), params.max_length_accel_mps2 * plant.dt_s() + 1e-12);
    previous = plant.reel_speed_mps();
  }
  EXPECT_NEAR(plant.reel_speed_mps(), params.max_length_rate_mps, 0.01);
  EXPECT_GT(plant.tension_n(), 0.5 * params.dynamic.reel_tension_n);
  plant.Command({-0.3, 0.0, 0.0});
  StepFor(plant, 4.0);
  EXPECT_NEAR(plant.reel_speed_mps(), -0.3, 0.03);
  EXPECT_FALSE(plant.slack());
}

TEST(DynamicPlant, TheChordNeverExceedsThePaidOutLengthAndTensionIsNeverNegative) {
  PlantParams params = Dynamic();
  params.gust_std_mps = 0.5;  // rough air
  DynamicPlant plant{params};
  plant.Reset({2.0, 0.4, 0.3}, 7);
  Rng rng(11);
  double worst = -1.0;
  for (int i = 0; i < 60000; ++i) {
    if (i % 500 == 0) plant.Command({0.6 * rng.StandardNormal(), 0.5 * rng.StandardNormal(), 0.5 * rng.StandardNormal()});
    plant.Step();
    worst = std::max(worst, plant.Position().norm() - plant.reel_length_m());
    ASSERT_GE(plant.tension_n(), 0.0);
    ASSERT_GE(plant.reel_length_m(), params.min_length_m - 1e-9);
    ASSERT_LE(plant.reel_length_m(), params.max_length_m + 1e-9);
    ASSERT_GE(plant.Position().y(), 0.0);
  }
  EXPECT_LE(worst, 1e-12);
}

// Slack itself: flown into the reel's minimum length, the drum stops hard, and the airframe's
// momentum carries it on: nothing the flight controller can do stops the tether going slack.
TEST(DynamicPlant, GoesSlackAtTheReelsStopAndRetensionsWhenFlownOut) {
  const PlantParams params = QuietDynamic();
  DynamicPlant plant{params};
  plant.Reset({1.0, 0.3, 0.0}, 1);
  plant.Command({-0.6, 0.0, 0.0});
  bool went_slack = false;
  double largest_elevation_error = 0.0;
  for (int i = 0; i < 1500; ++i) {
    plant.Step();
    if (plant.slack()) {
      went_slack = true;
      // What tension is left is the catenary's own: the tether hangs under its weight.
      EXPECT_LT(plant.tension_n(), 0.1 * params.dynamic.reel_tension_n);
      EXPECT_LT(plant.Position().norm(), plant.reel_length_m());
      // The slack tether hangs from the airframe: the sensor reads it steeper than the chord, and
      // the encoder reads the paid-out length, longer than the chord.
      const SensorReading r = plant.Sense();
      largest_elevation_error = std::max(largest_elevation_error, r.tether.elevation - plant.Tether().elevation);
      EXPECT_GT(r.tether.length, plant.Tether().length);
    }
  }
  ASSERT_TRUE(went_slack);
  EXPECT_DOUBLE_EQ(plant.reel_length_m(), params.min_length_m);
  EXPECT_LT(plant.Position().norm(), params.min_length_m - 0.03);
  EXPECT_GT(largest_elevation_error, 10.0 * kDegToRad);
  // Flown out again, the tether comes taut, and held there it is at the reel's tension.
  plant.Command({0.2, 0.0, 0.0});
  StepFor(plant, 3.0);
  ExpectHeldTautAtTheReelsTension(plant, params, 5.0);
}

// Flown in faster than the drum can spin up (0.2 m/s^2), the flight controller's slack guard
// (docs/model.md, "Slack") reads the falling tension and closes no faster than the drum winds:
// the tether stays taut enough for the localiser, and the airframe still comes in.  Without the
// guard this flight went slack and the sensed elevation was more than 10 deg off the chord.
TEST(DynamicPlant, ClosingFasterThanTheDrumWindsTheSlackGuardKeepsTheTetherTaut) {
  PlantParams params = QuietDynamic();
  params.max_length_accel_mps2 = 0.2;
  DynamicPlant plant{params};
  plant.Reset({4.0, 0.3, 0.0}, 1);
  plant.Command({-0.6, 0.0, 0.0});
  double least_tension = std::numeric_limits<double>::infinity(), largest_elevation_error = 0.0;
  for (int i = 0; i < 1500; ++i) {
    plant.Step();
    EXPECT_FALSE(plant.slack()) << "step " << i;
    least_tension = std::min(least_tension, plant.tension_n());
    const SensorReading r = plant.Sense();
    largest_elevation_error = std::max(largest_elevation_error, std::abs(r.tether.elevation - plant.Tether().elevation));
  }
  EXPECT_GT(least_tension, 0.2 * params.dynamic.reel_tension_n);
  EXPECT_LT(largest_elevation_error, 5.0 * kDegToRad);
  // The drum's bound, not the guard, sets the pace: in 1.5 s from rest at 0.2 m/s^2 it winds
  // 0.225 m at most, and the airframe follows it in.
  EXPECT_LT(plant.Position().norm(), 4.0 - 0.15);
  // Stopped, the drum holds the tether taut at the reel's tension.
  ExpectHeldTautAtTheReelsTension(plant, params, 8.0);
}

// With the controllers frozen, drag, gusts and the tether's weight off and the drum unbounded,
// the system is conservative: a spherical pendulum in the constant force thrust + gravity, with
// the drum pulled in by the constant motor force.  Its energy drift is the integrator's.
TEST(DynamicPlant, FrozenAndFrictionlessItsEnergyDriftStaysSmall) {
  PlantParams params = QuietDynamic();
  params.dynamic.drag_area_m2 = 0.0;
  params.dynamic.tether_mass_kg_per_m = 0.0;
  params.dynamic.reel_damping_ns_per_m = 0.0;
  params.max_length_rate_mps = 1e3;
  params.max_length_accel_mps2 = 1e6;
  DynamicPlant plant{params};
  // High and long, so that the swing meets neither the ground nor a length stop (both inelastic).
  plant.Reset({10.0, 0.8, 0.0}, 1);
  plant.Command({0.0, 0.05, 0.05});
  StepFor(plant, 1.0);  // moving
  plant.Freeze();
  StepFor(plant, 2.0);  // the actuator lags settle on the frozen command (20 attitude time constants)
  const DynamicParams& d = params.dynamic;
  const Vec3 constant_force = plant.thrust_n() - d.mass_kg * kGravity * Vec3::UnitY();
  auto energy = [&] {
    return 0.5 * d.mass_kg * plant.velocity_mps().squaredNorm() +
           0.5 * d.reel_drum_mass_kg * plant.reel_speed_mps() * plant.reel_speed_mps() -
           constant_force.dot(plant.Position()) + d.reel_tension_n * plant.reel_length_m();
  };
  const double e0 = energy();
  double kinetic_max = 0.0, worst = 0.0, gap = 0.0, lowest = 1e9;
  for (int i = 0; i < 60000; ++i) {
    plant.Step();
    worst = std::max(worst, std::abs(energy() - e0));
    kinetic_max = std::max(kinetic_max, 0.5 * d.mass_kg * plant.velocity_mps().squaredNorm());
    gap = std::max(gap, std::abs(plant.reel_length_m() - plant.Position().norm()));
    lowest = std::min(lowest, plant.Position().y());
  }
  ASSERT_GT(kinetic_max, 0.01) << "the pendulum must actually swing";
  ASSERT_GT(lowest, 1.0);
  // docs/model.md quotes these (60 s, 60 000 steps).
  std::printf("energy drift %.3g J of kinetic %.3g J; chord within %.3g m of the paid-out length\n", worst,
              kinetic_max, gap);
  EXPECT_LT(worst, 0.005 * kinetic_max);
  EXPECT_LT(gap, 1e-9) << "taut all along: the chord is the paid-out length";
}

TEST(DynamicPlant, WithoutInputItsEnergyStaysBoundedInGustsAndNoise) {
  DynamicPlant plant{Dynamic()};
  plant.Reset({5.0, 0.7, -1.0}, 3);
  const Vec3 p0 = plant.Position();
  double fastest = 0.0, farthest = 0.0;
  for (int i = 0; i < 120000; ++i) {
    plant.Step();
    fastest = std::max(fastest, plant.velocity_mps().norm());
    farthest = std::max(farthest, (plant.Position() - p0).norm());
  }
  // It wanders with the localisation drift it believes (sigma 0.14 m), no more.
  EXPECT_LT(fastest, 0.5);
  EXPECT_LT(farthest, 1.5);
}

TEST(DynamicPlant, SameSeedSameBytesDifferentSeedDifferentFlight) {
  auto run = [](std::uint64_t seed) {
    DynamicPlant plant{Dynamic()};
    plant.Reset({2.0, 0.5, 0.3}, seed);
    std::vector<double> out;
    for (int i = 0; i < 3000; ++i) {
      plant.Command({0.1 * std::sin(i * 1e-3), 0.2, -0.1});
      plant.Step();
      if (i % 20 == 0) {
        const SensorReading r = plant.Sense();
        const Vec3 p = plant.Position();
        out.insert(out.end(), {p.x(), p.y(), p.z(), plant.tension_n(), r.tether.length, r.tether.elevation,
                               r.tether.azimuth});
      }
    }
    return out;
  };
  const auto a = run(42), b = run(42), c = run(43);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

// The plant keeps what one physics step computed for the next (the stiff limit's bound, the
// localiser's sighting of this step): a plant reused after Reset, whose caches were left by
// another flight, flies the bytes a fresh one flies.
TEST(DynamicPlant, AReusedPlantFliesTheBytesOfAFreshOne) {
  auto run = [](DynamicPlant& plant, const TetherState& start, std::uint64_t seed, double rate) {
    plant.Reset(start, seed);
    std::vector<double> out;
    for (int i = 0; i < 4000; ++i) {
      plant.Command({rate * std::sin(i * 2e-3), 0.2, -0.1});
      if (i % 20 == 0) {
        const SensorReading r = plant.Sense();
        out.insert(out.end(), {r.tether.length, r.tether.elevation, r.tether.azimuth});
      }
      plant.Step();
      out.insert(out.end(), {plant.Position().x(), plant.Position().y(), plant.tension_n(), plant.reel_length_m()});
    }
    return out;
  };
  PlantParams heavy = Dynamic();
  heavy.dynamic.tether_mass_kg_per_m *= 3.0;  // a catenary well away from the stiff limit, then taut
  for (const PlantParams& params : {Dynamic(), heavy}) {
    DynamicPlant fresh{params}, reused{params};
    run(reused, {25.0, 1.2, 2.0}, 9, -0.8);  // long and steep, closing on the reel: other caches
    reused.Reset({20.0, 1.0, 1.0}, 3);
    reused.Sense();  // a sighting for step 0 of another start
    const auto a = run(fresh, {3.0, 0.4, 0.3}, 42, 0.5), b = run(reused, {3.0, 0.4, 0.3}, 42, 0.5);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  }
}

TEST(DynamicPlant, NoNanForAnyCommandOrStart) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const TetherState starts[] = {{nan, nan, nan}, {-1.0, 2.0, 10.0}, {1e9, -1.0, 0.0}, {0.5, 0.5 * kPi, 0.0},
                                {45.0, 0.0, kPi}};
  const TetherState commands[] = {{inf, -inf, nan}, {1e12, 1e12, -1e12}, {-0.6, 0.8, 0.8}, {0.0, 5.0, 0.0}};
  for (const TetherState& s : starts) {
    for (const TetherState& u : commands) {
      DynamicPlant plant{Dynamic()};
      plant.Reset(s, 5);
      plant.Command(u);
      for (int i = 0; i < 20000; ++i) plant.Step();
      const SensorReading r = plant.Sense();
      ASSERT_TRUE(plant.Position().allFinite());
      ASSERT_TRUE(std::isfinite(r.tether.length) && std::isfinite(r.tether.elevation) && std::isfinite(r.tether.azimuth));
      ASSERT_TRUE(std::isfinite(plant.tension_n()));
    }
  }
}

TEST(DynamicPlant, AHeavyLongTetherHangsInItsCatenaryAndTheLocaliserCorrectsIt) {
  PlantParams params = QuietDynamic();
  params.dynamic.tether_mass_kg_per_m = 0.01;
  DynamicPlant plant{params};
  plant.Reset({30.0, 0.3, 0.0}, 1);
  StepFor(plant, 10.0);
  // Shallow catenary: excess = w^2 d^3 cos^2(theta) / (24 T^2), at the reel's 3 N.
  const double w = 0.01 * kGravity, d = plant.Position().norm(), c = std::cos(plant.Tether().elevation);
  const double excess = w * w * d * d * d * c * c / (24.0 * 9.0);
  EXPECT_NEAR(plant.reel_length_m() - d, excess, 0.02 * excess);
  EXPECT_NEAR(plant.tension_n(), params.dynamic.reel_tension_n, 0.01);
  EXPECT_FALSE(plant.slack());
  // The sensor reads the tangent (steeper by about w s / 2T) and the paid-out length; the
  // localiser removes both at the tension it expects, which is the tension there is.
  const SensorReading r = plant.Sense();
  EXPECT_NEAR(r.tether.elevation, plant.Tether().elevation, 1e-3);
  EXPECT_NEAR(r.tether.length, d, 1e-3);
}

// Regression: the flight controller closed on the reel as fast as the reel could wind, so any
// overshoot let a long heavy tether go slack; sagging, it made the localiser place the airframe
// metres too high, and the airframe came down (bench --suite safety, outdoor leg, plant band4).
TEST(DynamicPlant, ClosingOnTheReelAtFullCommandKeepsALongTetherTaut) {
  PlantParams params = Dynamic();
  params.max_length_rate_mps = 0.435;
  DynamicPlant plant{params};
  plant.Reset({28.0, 0.3, 0.4}, 2);
  plant.Command({-5.0, 0.0, 0.0});
  double worst_error = 0.0;
  int slack_steps = 0;
  for (int i = 0; i < 15000; ++i) {
    plant.Step();
    if (plant.slack()) ++slack_steps;
    if (i % 100 == 0) {
      const Vec3 seen = ToCartesian(plant.Sense().tether);
      worst_error = std::max(worst_error, (seen - plant.Position()).norm());
    }
  }
  EXPECT_EQ(slack_steps, 0);
  EXPECT_LT(worst_error, 1.0) << "the localisation drift alone is 0.14 m per axis";
  EXPECT_LT(plant.Position().norm(), 28.0 - 4.0) << "and it did come in";
}

TEST(DynamicPlant, FliesOverTheReelWithoutAStop) {
  // Nothing stops it short of the vertical: commanded up, it reaches the apex and goes over.
  DynamicPlant plant{QuietDynamic()};
  plant.Reset({2.0, 1.2, 0.0}, 1);
  plant.Command({0.0, 0.3, 0.0});
  double highest = 0.0;
  for (int i = 0; i < 4000; ++i) {
    plant.Step();
    highest = std::max(highest, plant.Tether().elevation);
  }
  EXPECT_GT(highest, 89.0 * kDegToRad);
}

TEST(DynamicPlant, StepAndSenseAllocateNothing) {
  DynamicPlant plant{Dynamic()};
  plant.Reset({2.0, 0.3, 0.0}, 0);
  const std::size_t before = tetherplan::testing::AllocationCount();
  for (int i = 0; i < 10000; ++i) {
    plant.Command({0.1, 0.1, 0.1});
    plant.Step();
    if (i % 20 == 0) (void)plant.Sense();
  }
  EXPECT_EQ(tetherplan::testing::AllocationCount(), before);
}

TEST(DynamicPlant, MakePlantBuildsTheModelTheParamsName) {
  EXPECT_NE(dynamic_cast<DynamicPlant*>(MakePlant(Dynamic()).get()), nullptr);
  EXPECT_EQ(dynamic_cast<DynamicPlant*>(MakePlant(PlantParams{}).get()), nullptr);
}

TEST(DynamicPlant, InvalidParamsAreRejectedNamingTheField) {
  PlantParams p = Dynamic();
  p.dynamic.thrust_to_weight = 1.2;  // cannot lift the airframe against the reel's 3 N
  try {
    DynamicPlant plant{p};
    FAIL() << "accepted a thrust that cannot lift the airframe";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    EXPECT_NE(std::string(e.what()).find("thrust_to_weight = 1.2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("reel_tension_n = 3"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// The tether round an edge (issue 22): a vertical edge 2 m in front of the reel.

const ContactEdge kPost{Vec3(0.3, 0.0, 2.0), Vec3(0.3, 3.0, 2.0)};

// Without contact edges the plant is the straight-tether plant, bit for bit.
TEST(DynamicPlantContacts, NoEdgesIsTheStraightPlantBitForBit) {
  const PlantParams p = Dynamic();
  DynamicPlant a(p), b(p);
  b.SetContactEdges({}, 0.5);
  a.Reset({3.0, 0.6, 0.4}, 5);
  b.Reset({3.0, 0.6, 0.4}, 5);
  ExpectTheSameFlightBitForBit(a, b, 6000);
  EXPECT_EQ(a.tension_n(), b.tension_n());
}

// Started wrapped round the post and told so, it hovers: the tension along the last segment at the
// reel's setpoint, the whole chain within the paid-out length, the encoder reading the whole chain.
TEST(DynamicPlantContacts, WrappedItHoversTheWholeChainWithinThePaidOutLength) {
  const PlantParams params = QuietDynamic();
  DynamicPlant plant{params};
  plant.SetContactEdges({kPost});
  const Vec3 uav(-0.6, 1.4, 3.6);
  plant.ResetWrapped(uav, {0}, 3);
  ASSERT_EQ(plant.tether_chain().wrapped().size(), 1u);
  const Vec3 reel = plant.virtual_reel();
  EXPECT_NEAR(reel.x(), 0.3, 1e-12);
  plant.CommandFrame(reel, plant.wrapped_length_m());
  plant.Command({0.0, 0.0, 0.0});
  double worst = -1.0;
  for (int k = 0; k < 10000; ++k) {
    plant.Step();
    worst = std::max(worst, plant.wrapped_length_m() + (plant.Position() - plant.virtual_reel()).norm() -
                                plant.reel_length_m());
  }
  EXPECT_LE(worst, 1e-9);
  EXPECT_LT((plant.Position() - uav).norm(), 0.02);
  EXPECT_NEAR(plant.tension_n(), params.dynamic.reel_tension_n, 0.05);
  EXPECT_EQ(plant.tether_chain().wrapped().size(), 1u);
  const double chain = plant.virtual_reel().norm() + (plant.Position() - plant.virtual_reel()).norm();
  EXPECT_NEAR(plant.Sense().tether.length, chain, 0.02);  // the localiser's sag correction aside
  const TetherState last = ToTether(plant.Position() - plant.virtual_reel()).state;
  EXPECT_NEAR(plant.Tether().azimuth, last.azimuth, 1e-12);
}

// Flown sideways across the post, the tether wraps round it: no jump, the reel moved to the post.
TEST(DynamicPlantContacts, SweptAcrossTheEdgeTheTetherWrapsWithoutAJump) {
  DynamicPlant plant{QuietDynamic()};
  plant.SetContactEdges({kPost});
  plant.Reset(ToTether(Vec3(1.5, 1.0, 3.0)).state, 7);
  plant.Command({0.0, 0.0, -0.25});  // azimuth decreasing: towards the edge's side
  Vec3 last = plant.Position();
  double largest_step = 0.0;
  bool wrapped = false;
  for (int k = 0; k < 20000 && !wrapped; ++k) {
    plant.Step();
    largest_step = std::max(largest_step, (plant.Position() - last).norm());
    last = plant.Position();
    wrapped = !plant.tether_chain().wrapped().empty();
  }
  ASSERT_TRUE(wrapped) << "the sweep never met the edge";
  for (int k = 0; k < 2000; ++k) {
    plant.Step();
    largest_step = std::max(largest_step, (plant.Position() - last).norm());
    last = plant.Position();
  }
  EXPECT_LT(largest_step, 5e-3);
  EXPECT_NEAR(plant.virtual_reel().x(), 0.3, 1e-9);
  EXPECT_NEAR(plant.virtual_reel().z(), 2.0, 1e-9);
  EXPECT_GT(plant.wrapped_length_m(), 1.9);
}

// Friction at the edge: paying out, the airframe pulls the tether out over the post against it,
// so it feels the drum's pull times the capstan factor e^(mu turn); without friction, the pull.
TEST(DynamicPlantContacts, EdgeFrictionRaisesTheTensionTheAirframeFeelsByTheCapstanFactor) {
  const PlantParams params = QuietDynamic();
  auto paying_out = [&](double mu, double* turn) {
    DynamicPlant plant{params};
    plant.SetContactEdges({kPost}, mu);
    plant.ResetWrapped(Vec3(-1.2, 1.4, 3.0), {0}, 3);
    plant.CommandFrame(plant.virtual_reel(), plant.wrapped_length_m());
    plant.Command({0.15, 0.0, 0.0});  // straight out along the last segment
    double tension = 0.0;
    int n = 0;
    for (int k = 0; k < 4000; ++k) {
      plant.Step();
      if (k >= 2000) {
        tension += plant.tension_n();
        ++n;
      }
    }
    EXPECT_GT(plant.reel_speed_mps(), 0.1);
    *turn = BendAngle(plant.tether_chain().chain(), plant.Position(), 0);
    return tension / n;
  };
  double turn0 = 0.0, turn = 0.0;
  const double free = paying_out(0.0, &turn0);
  const double rubbing = paying_out(0.5, &turn);
  ASSERT_GT(turn, 0.2);
  EXPECT_NEAR(turn, turn0, 0.02);
  EXPECT_NEAR(rubbing / free, std::exp(0.5 * turn), 0.05 * std::exp(0.5 * turn));
}

}  // namespace
}  // namespace tetherplan::model
