// Issue 21, fourth round: the square 1 m up, flown in the dynamic plant 30 % off the one its
// executor is told of (lags +30 %, limits -25 %, disturbances +30 %: the optimiser suite's
// `sluggish`).  Closing on a reel that has not spun up, the tether went slack, the sag put the
// localiser's height up to 0.9 m high, and the flight controller brought the airframe down to the
// ground (bench --suite safety --plant data/plants/dynamic.json: 7 contacts in 96 000 flights).
// The flight controller's slack guard (docs/model.md, "Slack") keeps these flights off the ground.
#include <gtest/gtest.h>

#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {
namespace {

// The square round the reel at 1 m, velocity control at 0.6 m/s through a waypoint every 0.8 m
// (the dynamic plant's optimised plans fly it so).
control::WaypointList Square() {
  const model::Vec3 corners[5] = {{2, 1, 2}, {2, 1, -2}, {-2, 1, -2}, {-2, 1, 2}, {2, 1, 2}};
  control::WaypointList out;
  for (int i = 0; i < 4; ++i)
    for (int k = i == 0 ? 0 : 1; k <= 5; ++k) {
      control::Waypoint w;
      w.position = corners[i] + (corners[i + 1] - corners[i]) * (k / 5.0);
      w.mode = control::Primitive::kVelocity;
      w.speed_mps = 0.6;
      w.acceptance_radius_m = 0.42;
      out.push_back(w);
    }
  return out;
}

TEST(SlackFlight, TheSquareOneMetreUpInASluggishDynamicPlantStaysOffTheGround) {
  model::PlantParams nominal;
  nominal.model = model::PlantModel::kDynamic;
  const control::WaypointList square = Square();
  const Scene scene;  // the ground and a 0.25 m sphere
  FlightBatch batch;
  batch.plans.push_back({&square, control::ControllerKind::kComposite, nullptr, 0.0, &scene});
  batch.plants = {model::ScaledPlant(nominal, 1.3, 0.75, 1.3)};
  batch.told = nominal;
  // The trials of 2000 (seed 11) that touched the ground without the guard: 9 did, and with it
  // only trial 1510 does, which is left out (the drift's tail is not the guard's to meet,
  // docs/safety.md).  Without the guard every one of these 8 touches the ground.
  for (int trial : {24, 221, 318, 744, 1062, 1382, 1630, 1860}) {
    const std::vector<BatchFlight> one = TrialsOverBand(0, 1, 1, 11, 0, trial);
    batch.flights.insert(batch.flights.end(), one.begin(), one.end());
  }
  const std::vector<FlownFlight> flown = FlyBatch(batch);
  for (std::size_t i = 0; i < flown.size(); ++i) {
    EXPECT_FALSE(flown[i].safety.collided) << "trial " << batch.flights[i].trial << ": " << flown[i].safety.Describe();
    EXPECT_EQ(flown[i].record.status, control::TrialStatus::kCompleted) << "trial " << batch.flights[i].trial;
  }
}

}  // namespace
}  // namespace tetherplan::planner
