// One batch of flights: the same flights as flown one by one, whatever the thread count or nesting.
#include "tetherplan/planner/flight_batch.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::planner {
namespace {

control::WaypointList Waypoints(const model::Polyline& path, double interval_m, control::Primitive mode) {
  control::WaypointList list;
  for (const Vec3& p : UniformSpacing(path, interval_m)) {
    control::Waypoint w;
    w.position = p;
    w.mode = mode;
    list.push_back(w);
  }
  return list;
}

bool SameBytes(const control::TrialMetrics& a, const control::TrialMetrics& b) {
  return a.trial == b.trial && a.completed == b.completed && a.status == b.status &&
         std::memcmp(&a.time_s, &b.time_s, sizeof(double)) == 0 &&
         std::memcmp(&a.cross_track_error_mean_m, &b.cross_track_error_mean_m, sizeof(double)) == 0 &&
         std::memcmp(&a.cross_track_error_max_m, &b.cross_track_error_max_m, sizeof(double)) == 0 &&
         std::memcmp(&a.angular_difference_mean_deg, &b.angular_difference_mean_deg, sizeof(double)) == 0 &&
         std::memcmp(&a.objective, &b.objective, sizeof(double)) == 0;
}

struct Fixture {
  model::Polyline path = {{1.5, 1.0, -1.5}, {1.5, 1.5, 1.0}, {-1.0, 1.2, 1.5}};
  model::Polyline path_b = {{-1.5, 1.0, -1.0}, {1.0, 2.0, -1.5}};
  control::WaypointList a = Waypoints(path, 0.5, control::Primitive::kVelocity);
  control::WaypointList b = Waypoints(path_b, 1.0, control::Primitive::kPosition);
  Scene scene;
  FlightBatch batch;
  Fixture() {
    scene.obstacles = {Obstacle::Box({-0.4, 0.0, 0.6}, {0.4, 0.8, 1.4})};
    batch.plans = {{&a, control::ControllerKind::kVelocity, &path, 0.01, &scene},
                   {&b, control::ControllerKind::kPosition, &path_b, 0.02, nullptr}};
    model::PlantBandOptions band;
    band.seed = 4;
    batch.plants = model::PlantBand(model::PlantParams{}, band);
    batch.flights = TrialsOverBand(0, static_cast<int>(batch.plants.size()), 6, 11, 0x100);
    const std::vector<BatchFlight> more = TrialsOverBand(1, static_cast<int>(batch.plants.size()), 5, 11, 0x100, 2);
    batch.flights.insert(batch.flights.end(), more.begin(), more.end());
  }
};

TEST(TrialsOverBand, TrialTInPlantTModPlantsOnItsStream) {
  const std::vector<BatchFlight> f = TrialsOverBand(3, 4, 6, 9, 100, 5);
  ASSERT_EQ(f.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(f[k].plan, 3);
    EXPECT_EQ(f[k].trial, 5 + k);
    EXPECT_EQ(f[k].plant, (5 + k) % 4);
    EXPECT_EQ(f[k].seed, model::DeriveSeed(9, 100 + 5 + k));
    EXPECT_FALSE(f[k].keep_samples);
  }
}

// Each flight is what Fly, AssessFlight, EndAtCollision and EvaluateTrial give by hand.
TEST(FlyBatch, EachFlightIsTheFlightFlownAlone) {
  Fixture fx;
  const std::vector<FlownFlight> flown = FlyBatch(fx.batch);
  ASSERT_EQ(flown.size(), fx.batch.flights.size());
  for (std::size_t i = 0; i < flown.size(); ++i) {
    const BatchFlight& f = fx.batch.flights[i];
    const BatchPlan& p = fx.batch.plans[static_cast<std::size_t>(f.plan)];
    control::FlightOptions options;
    options.executor.controller = p.controller;
    options.executor.limits = control::RateLimits::FromPlant(fx.batch.told);
    control::FlightRecord r = control::Fly(*p.waypoints, fx.batch.plants[static_cast<std::size_t>(f.plant)], options, f.seed);
    FlightSafety s;
    if (p.scene) {
      s = AssessFlight(r, *p.scene);
      EndAtCollision(r, s);
    }
    const control::TrialMetrics m = control::EvaluateTrial(f.trial, r, *p.reference, p.smoothness_weight_m_per_deg);
    EXPECT_TRUE(SameBytes(m, flown[i].metrics)) << "flight " << i;
    EXPECT_EQ(r.status, flown[i].record.status);
    EXPECT_EQ(s.samples, flown[i].safety.samples);
    EXPECT_EQ(s.uav_clearance_m, flown[i].safety.uav_clearance_m);
    EXPECT_TRUE(flown[i].record.samples.empty()) << "samples dropped unless kept";
  }
  EXPECT_GT(flown.front().safety.samples, 0) << "judged against its scene";
  EXPECT_EQ(flown.back().safety.samples, 0) << "no scene: not judged";
}

TEST(FlyBatch, TheSameWhateverTheThreadsAndWhenNested) {
  Fixture fx;
  fx.batch.threads = 1;
  const std::vector<FlownFlight> one = FlyBatch(fx.batch);
  fx.batch.threads = 2;
  const std::vector<FlownFlight> two = FlyBatch(fx.batch);
  // Inside another pool's job the batch runs in the calling thread: no thread is started.
  std::vector<std::vector<FlownFlight>> nested(2);
  fx.batch.threads = 0;
  control::ParallelFor(2, [&](int k) {
    EXPECT_TRUE(control::InParallelWorker());
    nested[static_cast<std::size_t>(k)] = FlyBatch(fx.batch);
  }, 2);
  EXPECT_FALSE(control::InParallelWorker());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(SameBytes(one[i].metrics, two[i].metrics)) << i;
    EXPECT_TRUE(SameBytes(one[i].metrics, nested[0][i].metrics)) << i;
    EXPECT_TRUE(SameBytes(one[i].metrics, nested[1][i].metrics)) << i;
  }
}

TEST(FlyBatch, ObserveSeesTheSamplesThatAreNotKept) {
  Fixture fx;
  fx.batch.flights.front().keep_samples = true;
  std::vector<std::size_t> seen(fx.batch.flights.size(), 0);
  fx.batch.observe = [&](int i, const FlownFlight& f) { seen[static_cast<std::size_t>(i)] = f.record.samples.size(); };
  const std::vector<FlownFlight> flown = FlyBatch(fx.batch);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_GT(seen[i], 100u) << i;
  EXPECT_EQ(flown.front().record.samples.size(), seen.front());
  EXPECT_TRUE(flown[1].record.samples.empty());
}

// A flight whose samples are dropped does not log their tether states (nothing reads them), and
// flies the bits of the same flight kept whole; a kept one has them, in both plants.
TEST(FlyBatch, KeptSamplesCarryTheTetherStateAndDroppedOnesFlyTheSameFlight) {
  for (const model::PlantModel kind : {model::PlantModel::kKinematic, model::PlantModel::kDynamic}) {
    Fixture fx;
    for (model::PlantParams& p : fx.batch.plants) p.model = kind;
    fx.batch.flights = TrialsOverBand(0, 1, 1, 11, 0x100);
    fx.batch.flights.push_back(fx.batch.flights.front());
    fx.batch.flights.front().keep_samples = true;
    std::vector<double> dropped_lengths;
    fx.batch.observe = [&](int i, const FlownFlight& f) {
      if (i == 1)
        for (const control::FlightSample& s : f.record.samples) dropped_lengths.push_back(s.tether.length);
    };
    const std::vector<FlownFlight> flown = FlyBatch(fx.batch);
    EXPECT_TRUE(SameBytes(flown[0].metrics, flown[1].metrics)) << static_cast<int>(kind);
    const std::vector<control::FlightSample>& kept = flown[0].record.samples;
    ASSERT_EQ(kept.size(), dropped_lengths.size());
    for (const control::FlightSample& s : kept) {
      ASSERT_GT(s.tether.length, 0.5) << s.t_s;
      ASSERT_NEAR(s.tether.length, (s.position - s.reel).norm(), 1e-9) << s.t_s;
    }
    for (double l : dropped_lengths) ASSERT_EQ(l, 0.0);
  }
}

TEST(FlyBatch, TheExecutorIsToldThePlantNotTheOneFlown) {
  // A plant slower than the one the executor is told: its commands saturate the plant, not the
  // executor's own limits, so the told plant changes the flight.
  Fixture fx;
  model::PlantParams slow;
  slow.max_length_rate_mps = 0.2;
  slow.max_elevation_rate_radps = 0.25;
  slow.max_azimuth_rate_radps = 0.25;
  fx.batch.plants = {slow};
  // Both plans: velocity control, whose commands may stay within the slow plant's rates, and
  // position control, whose PD loops ask for more.
  fx.batch.flights = TrialsOverBand(0, 1, 2, 3, 0);
  for (const BatchFlight& f : TrialsOverBand(1, 1, 2, 3, 0)) fx.batch.flights.push_back(f);
  fx.batch.told = model::PlantParams{};
  const std::vector<FlownFlight> told_default = FlyBatch(fx.batch);
  fx.batch.told = slow;
  const std::vector<FlownFlight> told_slow = FlyBatch(fx.batch);
  // Any of the flights' measures may show it (which one depends on the draws).
  bool differs = false;
  for (std::size_t i = 0; i < told_default.size(); ++i) {
    const control::TrialMetrics &a = told_default[i].metrics, &b = told_slow[i].metrics;
    differs = differs || a.objective != b.objective || a.time_s != b.time_s ||
              a.cross_track_error_max_m != b.cross_track_error_max_m;
  }
  EXPECT_TRUE(differs);
}

TEST(FlyBatch, AFlightNamingAMissingPlanOrPlantIsAUsageError) {
  Fixture fx;
  fx.batch.flights.push_back({2, 0, 0, 1});
  try {
    FlyBatch(fx.batch);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("plan 2"), std::string::npos) << e.what();
  }
  fx.batch.flights.back() = {0, 99, 0, 1};
  EXPECT_THROW(FlyBatch(fx.batch), Error);
  fx.batch.flights.back() = {0, -1, 0, 1};
  EXPECT_THROW(FlyBatch(fx.batch), Error);
}

TEST(FlyBatch, AnEmptyBatchFliesNothing) {
  FlightBatch batch;
  EXPECT_TRUE(FlyBatch(batch).empty());
}

}  // namespace
}  // namespace tetherplan::planner
