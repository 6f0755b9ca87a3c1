// Issue 9, "near the apex, go on where going on is possible": the paper's path 2 flown over the
// reel as it is (`--planning off`) in a plant 30 % more sluggish and noisier than the model, where
// localisation drift leaves the sensed position on the far side of the apex while the airframe is
// held at its elevation stop.  Before the apex recovery, 3-4 % of these flights ended `stuck`.
#include <gtest/gtest.h>

#include <atomic>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::planner {
namespace {

model::PlantParams Sluggish() {
  model::PlantParams p;
  const double slow = 1.3, fast = 0.7;
  p.reel_time_constant_s *= slow;
  p.airframe_time_constant_s *= slow;
  p.max_length_rate_mps *= fast;
  p.max_elevation_rate_radps *= fast;
  p.max_azimuth_rate_radps *= fast;
  p.max_length_accel_mps2 *= fast;
  p.max_angular_accel_radps2 *= fast;
  p.gust_std_mps *= slow;
  p.localisation_drift_std_m *= slow;
  p.length_noise_std_m *= slow;
  p.direction_noise_std_deg *= slow;
  return p;
}

// Flies `trials` seeded flights and counts those that end stuck.
int StuckFlights(control::ControllerKind controller, const std::string& spacing, bool recovery, int trials) {
  PlanRequest r;
  r.path = {{1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}};
  r.controller = controller;
  r.spacing = ParseSpacingSpec(spacing);
  r.planning = PlanningMode::kOff;
  r.prediction_trials = 0;
  const Plan plan = MakePlan(r).plan;
  const model::PlantParams plant = Sluggish();
  control::FlightOptions options;
  options.executor.controller = controller;
  options.executor.limits = control::RateLimits::FromPlant(plant);
  options.executor.recovery.enabled = recovery;
  std::atomic<int> stuck{0};
  control::ParallelFor(trials, [&](int t) {
    const control::FlightRecord record = control::Fly(plan.waypoints, plant, options, model::DeriveSeed(7, t));
    if (record.status == control::TrialStatus::kStuck) ++stuck;
  });
  return stuck;
}

TEST(ApexFlight, CompositeOverTheReelInASluggishPlantGoesOn) {
  // Without the recovery the test scene reproduces the trap (so this test fails on the old
  // executor); with it, no flight ends stuck.
  EXPECT_GE(StuckFlights(control::ControllerKind::kComposite, "uniform:0.5", false, 400), 6);
  EXPECT_EQ(StuckFlights(control::ControllerKind::kComposite, "uniform:0.5", true, 400), 0);
}

TEST(ApexFlight, PositionControlAtDenseSpacingGoesOn) {
  EXPECT_GE(StuckFlights(control::ControllerKind::kPosition, "uniform:0.2", false, 400), 6);
  EXPECT_EQ(StuckFlights(control::ControllerKind::kPosition, "uniform:0.2", true, 400), 0);
}

TEST(ApexFlight, VelocityControlKeepsThePapersTrap) {
  // The recovery is not for the paper's velocity primitive: it is still trapped at the apex.
  EXPECT_GE(StuckFlights(control::ControllerKind::kVelocity, "uniform:0.5", true, 200), 20);
}

// Issue 21: the plan `plan data/paths/path2.csv --planning off --plant data/plants/dynamic.json`
// writes flies path 2 over the reel as unguarded velocity legs.  About one flight in a thousand
// (trials 452 and 1167 of `simulate --seed 7`) stalls at 76-77 deg, 1.43 m short of the last
// waypoint, and ended stuck; now that stall gets the composite's recovery at the stuck time, and
// every flight that did not stall for that long is flown bit for bit as before.
TEST(ApexFlight, AnUnguardedVelocityLegsStallIsRecoveredAndNoOtherFlightChanges) {
  model::PlantParams plant;
  plant.model = model::PlantModel::kDynamic;
  control::WaypointList waypoints(3);
  waypoints[0].position = {1.06, 1.5, 1.06};
  waypoints[1].position = {0.0, 1.5, 0.0};
  waypoints[2].position = {-1.06, 1.5, -1.06};
  for (int k = 0; k < 3; ++k) {
    waypoints[k].speed_mps = 0.32;
    waypoints[k].acceptance_radius_m = k < 2 ? 0.8 : 0.4;
    waypoints[k].guarded = k == 0;
  }
  control::FlightOptions options;
  options.executor.controller = control::ControllerKind::kComposite;
  options.executor.limits = control::RateLimits::FromPlant(plant);
  auto fly = [&](int trial, bool recovery) {
    control::FlightOptions o = options;
    o.executor.recovery.enabled = recovery;
    return control::Fly(waypoints, plant, o, model::DeriveSeed(7, static_cast<std::uint64_t>(trial)));
  };
  for (int trial : {452, 1167}) {
    const control::FlightRecord paper = fly(trial, false), recovered = fly(trial, true);
    EXPECT_EQ(paper.status, control::TrialStatus::kStuck) << trial << ": " << paper.fault;
    EXPECT_EQ(recovered.status, control::TrialStatus::kCompleted) << trial << ": " << recovered.fault;
    EXPECT_EQ(recovered.recoveries, 1) << trial;
  }
  // Flights that hold still for seconds near the apex and then go on (trial 0 is one of them)
  // keep the paper's primitive: the same samples with and without the recovery.
  for (int trial : {0, 1, 2, 42}) {
    const control::FlightRecord paper = fly(trial, false), recovered = fly(trial, true);
    ASSERT_EQ(paper.samples.size(), recovered.samples.size()) << trial;
    EXPECT_EQ(recovered.recoveries, 0) << trial;
    EXPECT_EQ(paper.status, recovered.status) << trial;
    for (std::size_t i = 0; i < paper.samples.size(); ++i)
      ASSERT_EQ(paper.samples[i].position, recovered.samples[i].position) << trial << " sample " << i;
  }
}

}  // namespace
}  // namespace tetherplan::planner
