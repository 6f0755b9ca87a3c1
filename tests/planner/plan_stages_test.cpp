// MakePlan's three stages, each called alone: the reference, the waypoints on it, the safety
// verification; and MakePlan as their composition.
#include <gtest/gtest.h>

#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/motion_validity.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/reference.hpp"

namespace tetherplan::planner {
namespace {

ReferenceRequest BoxAcross() {
  ReferenceRequest r;
  r.corners = {{-1.5, 1.0, 1.0}, {1.5, 1.0, 1.0}};
  r.source = "box";
  r.scene.uav_radius_m = 0.2;
  r.scene.obstacles = {Obstacle::Box({-0.4, 0.0, 0.6}, {0.4, 1.8, 1.4})};
  r.seed = 3;
  return r;
}

TEST(BuildReference, KeepsAValidLegAndDetoursAnInvalidOne) {
  ReferenceRequest clear = BoxAcross();
  clear.scene.obstacles.clear();
  const Reference straight = BuildReference(clear, {0.0});
  EXPECT_EQ(straight.points, clear.corners);
  EXPECT_EQ(straight.leg_of_segment, std::vector<int>{0});
  EXPECT_TRUE(straight.detours.empty());

  const ReferenceRequest box = BoxAcross();
  const Reference detour = BuildReference(box, {0.0});
  ASSERT_GT(detour.points.size(), 2u);
  EXPECT_EQ(detour.points.front(), box.corners.front());
  EXPECT_EQ(detour.points.back(), box.corners.back());
  ASSERT_EQ(detour.detours.size(), 1u);
  EXPECT_EQ(detour.leg_of_segment.size(), detour.points.size() - 1);
  for (std::size_t k = 1; k < detour.points.size(); ++k)
    EXPECT_FALSE(CheckMotion(box.scene, detour.points[k - 1], detour.points[k])) << "segment " << k;
  // The same request, the same detour (its attempts are seeded from the request alone).
  EXPECT_EQ(BuildReference(box, {0.0}).points, detour.points);
  // A margin grows the obstacles the detour keeps clear of; --planning off keeps the leg.
  const Reference grown = BuildReference(box, {0.3});
  EXPECT_GT(grown.margins[0], 0.0);
  EXPECT_NE(grown.points, detour.points);
  ReferenceRequest off = box;
  off.planning = false;
  EXPECT_EQ(BuildReference(off, {0.3}).points, box.corners);
}

TEST(BuildReference, ALegWithNoDetourIsNoPlanNamingTheLeg) {
  ReferenceRequest r = BoxAcross();
  // A wall from the ground to beyond the tether's reach: no way round.
  r.scene.obstacles = {Obstacle::Box({-50.0, 0.0, 0.6}, {50.0, 60.0, 1.4})};
  r.detour.time_limit_s = 0.05;
  try {
    BuildReference(r, {0.0});
    FAIL() << "planned through a wall";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNoPlan);
    EXPECT_NE(std::string(e.what()).find("box: the leg from waypoint 1 to 2"), std::string::npos) << e.what();
  }
}

PlanRequest Request(const char* spacing, int safety_trials) {
  PlanRequest r;
  r.path = {{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}};
  r.spacing = ParseSpacingSpec(spacing);
  r.seed = 5;
  r.safety.trials = safety_trials;
  return r;
}

ReferenceRequest ReferenceOf(const PlanRequest& p) {
  ReferenceRequest r;
  r.corners = p.path;
  r.source = p.source;
  r.scene = p.scene;
  r.planning = p.planning == PlanningMode::kAuto;
  r.detour = p.detour;
  r.seed = p.seed;
  return r;
}

// The stages composed by hand are MakePlan, byte for byte.
TEST(PlanStages, ComposedByHandAreMakePlan) {
  for (const char* spacing : {"uniform:0.5", "optimized"}) {
    const PlanRequest request = Request(spacing, 40);
    const ReferenceRequest reference = ReferenceOf(request);
    const Reference ref = BuildReference(reference, {0.0, 0.0});
    const PlanResult spaced = SpaceReference(request, ref);
    EXPECT_FALSE(spaced.plan.safety.has) << "stage 2 does not verify";
    const PlanResult verified = VerifySafety(request, reference, ref, spaced);
    EXPECT_TRUE(verified.plan.safety.has);
    EXPECT_EQ(verified.plan.safety.trials, 40);
    EXPECT_EQ(PlanToJson(verified.plan), PlanToJson(MakePlan(request).plan)) << spacing;
  }
}

TEST(SpaceReference, UniformSpacingPredictsByFlying) {
  PlanRequest request = Request("uniform:1", 0);
  request.prediction_trials = 2;
  const Reference ref = BuildReference(ReferenceOf(request), {0.0, 0.0});
  const PlanResult r = SpaceReference(request, ref);
  EXPECT_EQ(r.plan.waypoints.size(), 7u);
  EXPECT_EQ(r.plan.predicted.trials, 2);
  EXPECT_GT(r.plan.predicted.cross_track_error_m, 0.0);
  EXPECT_EQ(r.plan.solver.status, "not_run");
  EXPECT_EQ(r.plan.planning, PlanningMode::kAuto);
}

TEST(VerifySafety, WithoutTrialsSaysSoAndKeepsThePlan) {
  const PlanRequest request = Request("uniform:0.5", 0);
  const ReferenceRequest reference = ReferenceOf(request);
  const Reference ref = BuildReference(reference, {0.0, 0.0});
  const PlanResult spaced = SpaceReference(request, ref);
  const PlanResult r = VerifySafety(request, reference, ref, spaced);
  EXPECT_EQ(PlanToJson(r.plan).find("\"waypoints\""), PlanToJson(spaced.plan).find("\"waypoints\""));
  EXPECT_EQ(r.plan.waypoints.size(), spaced.plan.waypoints.size());
  EXPECT_TRUE(r.plan.safety.has);
  EXPECT_EQ(r.plan.safety.trials, 0);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("not verified in flight"), std::string::npos);
}

// The optimiser's stage with its own request: the same waypoints as the plan MakePlan writes.
TEST(OptimizeReference, ItsOwnRequestIsTheStageMakePlanRuns) {
  PlanRequest request = Request("optimized", 0);
  const Reference ref = BuildReference(ReferenceOf(request), {0.0, 0.0});
  const OptimizerRequest opt = OptimizerRequestOf(request, ref.points);
  EXPECT_EQ(opt.reference, ref.points);
  EXPECT_EQ(opt.seed, request.seed);
  const OptimizedPlan optimized = OptimizeReference(opt);
  const Plan plan = MakePlan(request).plan;
  ASSERT_EQ(optimized.waypoints.size(), plan.waypoints.size());
  for (std::size_t k = 0; k < plan.waypoints.size(); ++k)
    EXPECT_EQ(optimized.waypoints[k].position, plan.waypoints[k].position) << k;
  EXPECT_EQ(optimized.selected, plan.selected);
  OptimizerRequest bad = opt;
  bad.options.finalists = 99;
  EXPECT_THROW(CalibratePrediction(bad), Error);
}

TEST(PlanningMode, ParsedAndWrittenAsTheContractNamesThem) {
  PlanningMode m = PlanningMode::kOff;
  EXPECT_TRUE(ParsePlanningMode("auto", &m));
  EXPECT_EQ(m, PlanningMode::kAuto);
  EXPECT_STREQ(ToString(m), "auto");
  EXPECT_TRUE(ParsePlanningMode("off", &m));
  EXPECT_EQ(m, PlanningMode::kOff);
  for (const char* bad : {"Auto", "", "on", "auto "}) {
    EXPECT_FALSE(ParsePlanningMode(bad, &m)) << bad;
    EXPECT_EQ(m, PlanningMode::kOff) << "unchanged";
  }
  EXPECT_FALSE(ParsePlanningMode(nullptr, &m));
  // A plan file's planning is one of the two, as a string.
  for (const char* value : {"\"on\"", "1", "null"}) {
    try {
      ParsePlanJson(std::string(R"({"format": "tetherplan-plan", "version": 1, "planning": )") + value +
                        R"(, "waypoints": [{"x": 1, "y": 1, "z": 1}]})",
                    "p.json");
      ADD_FAILURE() << value;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
      EXPECT_NE(std::string(e.what()).find("p.json: key \"planning\""), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tetherplan::planner
