#include "tetherplan/model/kinematic_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "alloc_counter.hpp"
#include "same_flight.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/model/tether_chain.hpp"
#include "tetherplan/model/tether_sensor.hpp"

namespace tetherplan::model {
namespace {

PlantParams Quiet() {
  PlantParams p;
  p.gust_std_mps = 0.0;
  p.length_noise_std_m = 0.0;
  p.direction_noise_std_deg = 0.0;
  p.localisation_drift_std_m = 0.0;
  return p;
}

TEST(Plant, SameSeedSameBytesDifferentSeedDifferentFlight) {
  auto run = [](std::uint64_t seed) {
    KinematicPlant plant{PlantParams{}};
    plant.Reset({2.0, 0.5, 0.3}, seed);
    std::vector<double> out;
    for (int i = 0; i < 3000; ++i) {
      plant.Command({0.1 * std::sin(i * 1e-3), 0.2, -0.1});
      plant.Step();
      if (i % 20 == 0) {
        const SensorReading r = plant.Sense();
        out.insert(out.end(), {plant.state().length, plant.state().elevation, plant.state().azimuth, r.tether.length,
                               r.tether.elevation, r.tether.azimuth});
      }
    }
    return out;
  };
  const auto a = run(42), b = run(42), c = run(43);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

TEST(Plant, EachAxisLagsItsCommandTheReelFasterThanTheAirframe) {
  const PlantParams params = Quiet();
  KinematicPlant plant{params};
  plant.Reset({2.0, 0.3, 0.0}, 1);
  plant.Command({0.1, 0.1, 0.1});
  // After one reel time constant the length rate is at 1 - 1/e of its command (within the
  // acceleration limit, which 0.1 m/s in 0.08 s does not reach).
  plant.AdvanceTo(params.reel_time_constant_s);
  EXPECT_NEAR(plant.rates().length, 0.1 * (1.0 - std::exp(-1.0)), 0.003);
  EXPECT_LT(plant.rates().elevation, 0.5 * plant.rates().length);
  plant.AdvanceTo(params.airframe_time_constant_s);
  EXPECT_NEAR(plant.rates().elevation, 0.1 * (1.0 - std::exp(-1.0)), 0.003);
  EXPECT_NEAR(plant.rates().azimuth, 0.1 * (1.0 - std::exp(-1.0)), 0.003);
}

TEST(Plant, RateAndAccelerationLimitsHold) {
  const PlantParams params = Quiet();
  KinematicPlant plant{params};
  plant.Reset({5.0, 0.3, 0.0}, 1);
  plant.Command({100.0, -100.0, 100.0});
  double previous = 0.0;
  for (int i = 0; i < 3000; ++i) {
    plant.Step();
    ASSERT_LE(std::abs(plant.rates().length), params.max_length_rate_mps + 1e-12);
    ASSERT_LE(std::abs(plant.rates().elevation), params.max_elevation_rate_radps + 1e-12);
    ASSERT_LE(std::abs(plant.rates().azimuth), params.max_azimuth_rate_radps + 1e-12);
    ASSERT_LE(std::abs(plant.rates().azimuth - previous), params.max_angular_accel_radps2 * plant.dt_s() + 1e-12);
    previous = plant.rates().azimuth;
  }
  EXPECT_NEAR(plant.rates().length, params.max_length_rate_mps, 1e-9);
}

TEST(Plant, LengthStaysWithinLimitsUnderGustsAndCommands) {
  PlantParams params;
  params.gust_std_mps = 2.0;  // a storm
  params.max_length_m = 3.0;
  KinematicPlant plant{params};
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    plant.Reset({2.9, 0.4, 0.0}, seed);
    for (int i = 0; i < 20000; ++i) {
      plant.Command({(i / 2000) % 2 ? 5.0 : -5.0, 0.0, 0.0});
      plant.Step();
      ASSERT_LE(plant.state().length, params.max_length_m) << seed;
      ASSERT_GE(plant.state().length, params.min_length_m) << seed;
      ASSERT_GE(plant.state().elevation, params.min_elevation_deg * kDegToRad) << seed;
      ASSERT_LE(plant.state().elevation, params.max_elevation_deg * kDegToRad) << seed;
    }
  }
}

TEST(Plant, ElevationStopsShortOfVertical) {
  const PlantParams params = Quiet();
  KinematicPlant plant{params};
  plant.Reset({2.0, 1.3, 0.0}, 1);
  plant.Command({0.0, 1.0, 0.0});
  plant.AdvanceTo(5.0);
  EXPECT_DOUBLE_EQ(plant.state().elevation, params.max_elevation_deg * kDegToRad);
  EXPECT_EQ(plant.rates().elevation, 0.0);
  plant.Command({0.0, -1.0, 0.0});
  plant.AdvanceTo(15.0);
  EXPECT_DOUBLE_EQ(plant.state().elevation, 0.0);  // the ground
}

TEST(Plant, StartIsClampedIntoTheLimits) {
  KinematicPlant plant{Quiet()};
  plant.Reset({100.0, 2.0, 7.0}, 0);
  EXPECT_EQ(plant.state().length, 45.0);
  EXPECT_DOUBLE_EQ(plant.state().elevation, 85.0 * kDegToRad);
  EXPECT_NEAR(plant.state().azimuth, WrapAngle(7.0), 1e-15);
  plant.Reset({std::nan(""), std::nan(""), std::nan("")}, 0);
  EXPECT_TRUE(std::isfinite(plant.state().length));
}

TEST(Plant, NonFiniteCommandsCountAsZero) {
  KinematicPlant plant{Quiet()};
  plant.Reset({2.0, 0.3, 0.0}, 0);
  plant.Command({std::nan(""), INFINITY, -INFINITY});
  plant.AdvanceTo(1.0);
  EXPECT_EQ(plant.rates().length, 0.0);
  EXPECT_DOUBLE_EQ(plant.state().elevation, 0.3);
}

TEST(Plant, AzimuthNoiseGrowsLikeOneOverCosElevation) {
  PlantParams params = Quiet();
  params.direction_noise_std_deg = 1.0;
  auto azimuth_std = [&](double elevation) {
    KinematicPlant plant{params};
    plant.Reset({2.0, elevation, 0.5}, 7);
    double sum2 = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double e = WrapAngle(plant.Sense().tether.azimuth - 0.5);
      sum2 += e * e;
    }
    return std::sqrt(sum2 / n);
  };
  const double at0 = azimuth_std(0.0), at60 = azimuth_std(60.0 * kDegToRad), at80 = azimuth_std(80.0 * kDegToRad);
  EXPECT_NEAR(at0, 1.0 * kDegToRad, 0.05 * kDegToRad);
  EXPECT_NEAR(at60 / at0, 2.0, 0.1);
  EXPECT_NEAR(at80 / at0, 1.0 / std::cos(80.0 * kDegToRad), 0.4);
}

TEST(Plant, LocalisationDriftHasItsStationaryStd) {
  PlantParams params = Quiet();
  params.localisation_drift_std_m = 0.14;
  KinematicPlant plant{params};
  double sum2 = 0.0;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    plant.Reset({2.0, 0.3, 0.0}, seed);
    for (int k = 0; k < 60; ++k) {
      plant.AdvanceTo(k * 2.0);
      sum2 += plant.localisation_drift_m().squaredNorm();
      n += 3;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.14, 0.02);
}

TEST(Plant, InjectedSensorFaults) {
  PlantParams params;
  params.sensor_fault = SensorFault::kNonFinite;
  params.sensor_fault_time_s = 1.0;
  KinematicPlant plant{params};
  plant.Reset({2.0, 0.3, 0.0}, 0);
  plant.AdvanceTo(0.5);
  EXPECT_TRUE(std::isfinite(plant.Sense().tether.length));
  plant.AdvanceTo(1.0);
  EXPECT_TRUE(std::isnan(plant.Sense().tether.length));

  params.sensor_fault = SensorFault::kFrozen;
  KinematicPlant frozen{params};
  frozen.Reset({2.0, 0.3, 0.0}, 0);
  frozen.AdvanceTo(0.99);
  const SensorReading before = frozen.Sense();
  frozen.Command({0.2, 0.2, 0.2});
  frozen.AdvanceTo(2.0);
  const SensorReading after = frozen.Sense();
  EXPECT_EQ(after.tether.length, before.tether.length);
  EXPECT_EQ(after.tether.azimuth, before.tether.azimuth);
}

// The reading's Cartesian form (what the dynamic plant's flight controller fuses) is the position
// its angles say, with every fault as the angles have it.
TEST(TetherSensorReading, ItsBelievedPositionIsEquationOneOfItsAnglesUnderNoiseDriftAndFaults) {
  PlantParams params;
  params.direction_noise_std_deg = 2.0;
  params.localisation_drift_std_m = 0.3;
  Rng rng(20261224);
  TetherSensor sensor;
  sensor.Configure(params, 0.01);
  sensor.Reset(7, TetherState{2.0, 0.3, 0.1});
  for (int i = 0; i < 20000; ++i) {
    const TetherState seen{1.0, -0.2 + 1.7 * rng.Uniform01(), -kPi + 2.0 * kPi * rng.Uniform01()};
    const double length = 0.5 + 44.0 * rng.Uniform01();
    const SensorReading r = sensor.Read(0.01 * i, length, seen);
    ASSERT_LE((ToCartesian(r.tether) - r.believed).norm(), 1e-12 * std::max(1.0, r.tether.length)) << i;
    sensor.AdvanceDrift();
  }
  params.sensor_fault = SensorFault::kFrozen;
  params.sensor_fault_time_s = 1.0;
  sensor.Configure(params, 0.01);
  const SensorReading last = sensor.Read(0.5, 3.0, TetherState{1.0, 0.4, 0.2});
  const SensorReading frozen = sensor.Read(1.5, 9.0, TetherState{1.0, 0.1, -1.0});
  EXPECT_EQ(frozen.believed, last.believed);
  EXPECT_EQ(frozen.tether.length, last.tether.length);
  params.sensor_fault = SensorFault::kNonFinite;
  sensor.Configure(params, 0.01);
  const SensorReading lost = sensor.Read(1.5, 3.0, TetherState{1.0, 0.4, 0.2});
  EXPECT_TRUE(std::isnan(lost.believed.x()) && std::isnan(lost.believed.y()) && std::isnan(lost.believed.z()));
}

// The dynamic flight controller reads the believed position alone (ReadBelieved): the same noise
// draws and the same bits as a full reading's, and a frozen sensor repeats the angles of the last
// good reading whichever way it was read (taken from its position when asked, not before).
TEST(TetherSensorReading, TheBelievedPositionAloneIsTheFullReadingsWithoutItsAngles) {
  PlantParams params;
  params.direction_noise_std_deg = 2.0;
  params.length_noise_std_m = 0.05;
  params.localisation_drift_std_m = 0.3;
  params.sensor_fault = SensorFault::kFrozen;
  params.sensor_fault_time_s = 20.0;  // the last good reading, at 19.99 s, one without its angles
  Rng rng(20261225);
  TetherSensor full, alone;
  for (TetherSensor* s : {&full, &alone}) {
    s->Configure(params, 0.01);
    s->Reset(11, TetherState{2.0, 0.3, 0.1});
  }
  auto same = [](const TetherState& a, const TetherState& b) {
    return a.length == b.length && a.elevation == b.elevation && a.azimuth == b.azimuth;
  };
  Vec3 last_good = Vec3::Zero();
  for (int i = 0; i < 3000; ++i) {
    const TetherState seen{1.0, -0.2 + 1.7 * rng.Uniform01(), -kPi + 2.0 * kPi * rng.Uniform01()};
    const double length = 0.5 + 44.0 * rng.Uniform01();
    const double t = 0.01 * i;
    const SensorReading r = full.Read(t, length, seen);
    // Every third reading of the other sensor is a full one too: the two may be mixed.
    const Vec3 b = i % 3 == 0 ? alone.Read(t, length, seen).believed : alone.ReadBelieved(t, length, Basis(seen));
    ASSERT_EQ(r.believed, b) << i;
    if (t < params.sensor_fault_time_s) {
      ASSERT_TRUE(same(r.tether, ToTether(r.believed).state)) << i;
      last_good = b;
    } else {
      // Frozen: the angles of the last good reading (taken without them), Eq. 2 of its position.
      ASSERT_TRUE(same(alone.Read(t, length, seen).tether, ToTether(last_good).state)) << i;
      ASSERT_TRUE(same(r.tether, ToTether(last_good).state)) << i;
    }
    full.AdvanceDrift();
    alone.AdvanceDrift();
  }
  params.sensor_fault = SensorFault::kNonFinite;
  alone.Configure(params, 0.01);
  EXPECT_FALSE(std::isfinite(alone.ReadBelieved(31.0, 3.0, Basis(TetherState{1.0, 0.4, 0.2})).norm()));
}

TEST(Plant, StepAndSenseAllocateNothing) {
  KinematicPlant plant{PlantParams{}};
  plant.Reset({2.0, 0.3, 0.0}, 0);
  const std::size_t before = tetherplan::testing::AllocationCount();
  for (int i = 0; i < 10000; ++i) {
    plant.Command({0.1, 0.1, 0.1});
    plant.Step();
    if (i % 20 == 0) (void)plant.Sense();
  }
  EXPECT_EQ(tetherplan::testing::AllocationCount(), before);
}

TEST(Plant, InvalidParamsAreRejectedNamingTheField) {
  PlantParams p;
  p.min_length_m = 50.0;
  try {
    KinematicPlant plant{p};
    FAIL() << "accepted min_length_m > max_length_m";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    EXPECT_NE(std::string(e.what()).find("min_length_m = 50"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_length_m = 45"), std::string::npos) << e.what();
  }
}

// Round an edge (issue 22): a vertical edge 2 m in front of the reel; the UAV swept across the
// line from the reel through it by a constant azimuth rate.  The tether wraps once, the UAV does
// not jump when the state is re-expressed about the edge, the encoder reads the whole chain and
// the reading's direction is the last segment's, and no step allocates.
TEST(KinematicPlantContacts, WrapsRoundAnEdgeWithoutAJumpReadingTheWholeChainAndAllocatingNothing) {
  PlantParams p;
  p.gust_std_mps = 0.0;
  p.length_noise_std_m = 0.0;
  p.direction_noise_std_deg = 0.0;
  p.localisation_drift_std_m = 0.0;
  KinematicPlant plant(p);
  const ContactEdge edge{Vec3(0.3, 0.0, 2.0), Vec3(0.3, 3.0, 2.0)};
  plant.SetContactEdges({edge});
  plant.Reset(ToTether(Vec3(1.5, 1.0, 3.0)).state, 7);
  plant.Command(TetherState{0.0, 0.0, -0.3});  // azimuth decreasing: towards the edge's side
  Vec3 last = plant.Position();
  double largest_step = 0.0;
  std::size_t allocations = 0;
  bool wrapped = false;
  for (int k = 0; k < 6000 && !wrapped; ++k) {
    const std::size_t before = tetherplan::testing::AllocationCount();
    plant.Step();
    allocations += tetherplan::testing::AllocationCount() - before;
    largest_step = std::max(largest_step, (plant.Position() - last).norm());
    last = plant.Position();
    wrapped = !plant.tether_chain().wrapped().empty();
  }
  ASSERT_TRUE(wrapped) << "the sweep never met the edge";
  EXPECT_EQ(allocations, 0u);
  // The UAV moves at most its speed times the step: no jump at the re-expression.
  for (int k = 0; k < 500; ++k) {
    plant.Step();
    largest_step = std::max(largest_step, (plant.Position() - last).norm());
    last = plant.Position();
  }
  EXPECT_LT(largest_step, 5e-3);
  const Vec3 reel = plant.virtual_reel();
  EXPECT_NEAR(reel.x(), 0.3, 1e-9);
  EXPECT_NEAR(reel.z(), 2.0, 1e-9);
  const Vec3 uav = plant.Position();
  const double chain = reel.norm() + (uav - reel).norm();
  const SensorReading r = plant.Sense();
  EXPECT_NEAR(r.tether.length, chain, 1e-9);
  const TetherState last_segment = ToTether(uav - reel).state;
  EXPECT_NEAR(r.tether.elevation, last_segment.elevation, 1e-9);
  EXPECT_NEAR(r.tether.azimuth, last_segment.azimuth, 1e-9);
  EXPECT_NEAR(plant.wrapped_length_m(), reel.norm(), 1e-9);
}

// Behind a contact the drift is what it is with the tether straight: the reading's believed point
// (its length along the direction it reads) is the whole chain's length along the last segment,
// off by the drift's offset, whose stationary spread is localisation_drift_std_m per axis.  The
// UAV here is 0.81 m beyond the edge and 2.27 m of tether is wrapped before it: with the drift an
// offset of the last segment about the edge (the sensing before 2026-12-24), the believed point
// moved up to L / l = 3.8 times as far across the tether (this test read an RMS of 0.44 m per
// axis), and the lever of the contact's slide carried that into the flights (docs/model.md, "Why
// the drift is the whole chain's behind a contact").
TEST(KinematicPlantContacts, BehindAContactTheDriftIsTheWholeChainsAsWithTheTetherStraight) {
  PlantParams p;
  p.gust_std_mps = 0.0;
  p.length_noise_std_m = 0.0;
  p.direction_noise_std_deg = 0.0;
  const ContactEdge edge{Vec3(0.3, 0.0, 2.0), Vec3(0.3, 3.0, 2.0)};
  const Vec3 uav(-0.1, 1.4, 2.6);
  double sum_sq = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    KinematicPlant plant(p);
    plant.SetContactEdges({edge});
    plant.ResetWrapped(uav, {0}, seed);
    ASSERT_EQ(plant.tether_chain().wrapped().size(), 1u);
    const Vec3 reel = plant.virtual_reel();
    const double l = (uav - reel).norm(), whole = plant.wrapped_length_m() + l;
    ASSERT_GT(plant.wrapped_length_m(), 2.0 * l);
    const Vec3 offset = ToCartesian(plant.Sense().tether) - whole * (uav - reel) / l;
    sum_sq += offset.squaredNorm();
    n += 3;
  }
  const double rms = std::sqrt(sum_sq / n);
  EXPECT_GT(rms, 0.8 * p.localisation_drift_std_m);
  EXPECT_LT(rms, 1.2 * p.localisation_drift_std_m);
}

// Without contact edges the plant is the straight-tether plant, bit for bit.
// The plant takes its state's sines and cosines once per state (the log's position, the slow
// processes and the sensor share them): its position stays Eq. 1 of its state bit for bit, every
// physics step, under random commands, gusts and stops.
// In a still plant, one angle held while the other moves, or both while the length does.
TEST(Plant, ItsPositionIsEquationOneOfItsStateBitForBit) {
  for (const PlantParams& params : {PlantParams{}, Quiet()}) {
    KinematicPlant plant{params};
    plant.Reset({3.0, 0.4, -0.7}, 9);
    Rng rng;
    rng.Seed(3);
    for (int k = 0; k < 24000; ++k) {
      if (k % 20 == 0) {
        plant.Sense();
        const double r = rng.Uniform01() - 0.5;
        // Random rates; the azimuth alone, the elevation held at its ground stop; the elevation
        // alone; the length alone.
        const int phase = (k / 2000) % 4;
        plant.Command(phase == 0   ? TetherState{r, 0.6 * (rng.Uniform01() - 0.5), 0.6 * (rng.Uniform01() - 0.5)}
                      : phase == 1 ? TetherState{0.0, -0.5, r}
                      : phase == 2 ? TetherState{0.0, 0.5 * r, 0.0}
                                   : TetherState{r, 0.0, 0.0});
      }
      plant.Step();
      const Vec3 p = plant.Position(), q = ToCartesian(plant.state());
      ASSERT_EQ(std::memcmp(p.data(), q.data(), sizeof(double) * 3), 0) << "step " << k;
    }
  }
}

TEST(KinematicPlantContacts, NoEdgesIsTheStraightPlantBitForBit) {
  PlantParams p;
  KinematicPlant a(p), b(p);
  b.SetContactEdges({});
  a.Reset(ToTether(Vec3(1.0, 2.0, 3.0)).state, 5);
  b.Reset(ToTether(Vec3(1.0, 2.0, 3.0)).state, 5);
  ExpectTheSameFlightBitForBit(a, b, 3000);
}

}  // namespace
}  // namespace tetherplan::model
