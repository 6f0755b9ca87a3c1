// Issue 9's acceptance: in every obstacle scene of `bench --suite safety`, the plan `plan` makes
// flies 200 flights over the judging plants (the default and eleven off it by up to 30 %, on seeds
// the planner never saw) without the UAV or its tether touching anything, while the plan made
// without the verification (--safety-trials 0, what main made before) hits the obstacle.
#include <gtest/gtest.h>

#include <atomic>
#include <string>

#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/flight_judgement.hpp"

namespace tetherplan::campaign {
namespace {

int Collisions(const planner::Plan& plan, int flights) {
  const std::vector<campaign::SuitePlant> plants = campaign::SafetyPlants();
  control::FlightOptions options;
  options.executor.controller = plan.controller;
  std::atomic<int> collided{0};
  control::ParallelFor(flights, [&](int t) {
    const control::FlightRecord r =
        control::Fly(plan.waypoints, plants[t % plants.size()].params, options, model::DeriveSeed(99, t));
    if (planner::AssessFlight(r, plan.scene).collided) ++collided;
  });
  return collided;
}

planner::PlanRequest Request(const campaign::SuiteMission& m, int safety_trials) {
  planner::PlanRequest r = campaign::MissionRequest(m, 1);
  r.spacing = planner::ParseSpacingSpec("uniform:0.5");
  r.safety.trials = safety_trials;
  return r;
}

class SafetyScenes : public ::testing::TestWithParam<int> {};

TEST_P(SafetyScenes, VerifiedPlanFlies200FlightsWithoutTouchingAnything) {
  planner::ConfigureOmpl(1);
  const campaign::SuiteMission& m = campaign::SafetyMissions()[static_cast<std::size_t>(GetParam())];
  const planner::Plan unverified = planner::MakePlan(Request(m, 0)).plan;
  EXPECT_GT(Collisions(unverified, 200), 0) << m.name << ": the scene must be one that unverified plans hit";
  // Every plan the verification writes flies clean.  It may also refuse one it cannot prove (exit
  // 4): the slot, 0.1 m each side, at 0.5 m spacing is refused on 2 or 3 of the seeds 1-8 with
  // either normal sampler (Box-Muller before 2026-12-17, the ziggurat after).  A scene whose plans
  // are all refused fails, unless every refusal is for a corner of the input that the plan cannot
  // move (tether_box: at its end corner the tether passes 0.18 m from the box, within reach of the
  // arrival error in the band's stressed corner).
  int written = 0, at_a_corner = 0;
  for (const char* spacing : {"uniform:0.5", "optimized"}) {
    planner::PlanRequest r = Request(m, 200);
    r.spacing = planner::ParseSpacingSpec(spacing);
    try {
      const planner::PlanResult verified = planner::MakePlan(r);
      ++written;
      EXPECT_EQ(verified.plan.safety.collisions, 0) << m.name << " " << spacing;
      EXPECT_EQ(Collisions(verified.plan, 200), 0) << m.name << " " << spacing;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kNoPlan) << m.name << " " << spacing << ": " << e.what();
      if (std::string(e.what()).find("a corner of the input that the plan cannot move") != std::string::npos)
        ++at_a_corner;
    }
  }
  if (written == 0) {
    EXPECT_EQ(at_a_corner, 2) << m.name << ": no plan written, and a refusal not at a corner";
  }
}

std::string SceneName(const ::testing::TestParamInfo<int>& scene) {
  return campaign::SafetyMissions()[static_cast<std::size_t>(scene.param)].name;
}
INSTANTIATE_TEST_SUITE_P(All, SafetyScenes, ::testing::Range(0, static_cast<int>(campaign::SafetyMissions().size())), SceneName);

}  // namespace
}  // namespace tetherplan::campaign
