// OMPL detours, OMPL's own habits: random queries per scene, re-checked densely and
// independently; an impossible query; the paper's path 2; a tether-only collision; determinism.
#include "tetherplan/planner/detour.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/motion_validity.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::planner {
namespace {

using model::kDegToRad;

Scene LoadScene(const std::string& name) {
  const char* root = std::getenv("TETHERPLAN_SOURCE_DIR");
  if (!root) throw std::runtime_error("TETHERPLAN_SOURCE_DIR is not set");
  const std::string path = std::string(root) + "/data/scenes/" + name;
  return ParseSceneJson(ReadTextFile(path), path);
}

// Independent of CheckMotion: every 1 cm point of the path, each with its straight tether.
int ViolationsEveryCentimetre(const Scene& scene, const model::Polyline& path) {
  int violations = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int n = 1 + static_cast<int>((path[i] - path[i - 1]).norm() / 0.01);
    for (int k = 0; k <= n; ++k)
      violations += CheckPoint(scene, path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(k) / n)) ? 1 : 0;
  }
  return violations;
}

Vec3 RandomValidPoint(const Scene& scene, model::Rng& rng) {
  while (true) {
    const Vec3 p = model::ToCartesian({0.8 + 3.2 * rng.Uniform01(), (5.0 + 70.0 * rng.Uniform01()) * kDegToRad,
                                       model::WrapAngle(6.2832 * rng.Uniform01())});
    if (!CheckPoint(scene, p)) return p;
  }
}

class RandomQueries : public ::testing::TestWithParam<std::string> {};

TEST_P(RandomQueries, AtLeast95PercentExactAndNoViolations) {
  ConfigureOmpl(7);
  const Scene scene = GetParam() == "default" ? Scene{} : LoadScene(GetParam());
  model::Rng rng(11);
  int found = 0, violations = 0;
  DetourOptions options;
  options.time_limit_s = 1.0;
  for (int q = 0; q < 100; ++q) {
    const Vec3 a = RandomValidPoint(scene, rng), b = RandomValidPoint(scene, rng);
    const DetourResult r = PlanDetour(scene, a, b, options);
    if (r.status != DetourStatus::kFound) continue;
    ++found;
    ASSERT_EQ(r.path.front(), a);
    ASSERT_EQ(r.path.back(), b);
    violations += ViolationsEveryCentimetre(scene, r.path);
    ASSERT_FALSE(DenseRecheck(scene, r.path)) << "query " << q;
  }
  EXPECT_GE(found, 95) << GetParam();
  EXPECT_EQ(violations, 0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Scenes, RandomQueries, ::testing::Values("default", "studio_pillar.json", "tether_wall.json", "cluttered.json"),
                         [](const auto& param_info) { return param_info.param.substr(0, param_info.param.find('.')); });

// The iteration budget, not the clock, ends a search that finds nothing: all of it is used, the
// clock's guard (far off) does not act, and the failure is the same on any machine.  Before, a
// 0.3 s clock did, and on a loaded host 3 of 33 contact plans changed (docs/planner.md).
TEST(Detour, TheIterationBudgetNotTheClockEndsAnImpossibleSearch) {
  ConfigureOmpl(3);
  const Scene scene = LoadScene("walled_goal.json");
  const Vec3 goal{0.0, 1.0, 3.0}, start{2.5, 1.0, 0.0};
  ASSERT_FALSE(CheckPoint(scene, goal)) << "the goal itself must be valid (its tether passes the slit)";
  ASSERT_FALSE(CheckPoint(scene, start));
  DetourOptions options;
  options.iterations = 20000;
  options.time_limit_s = 600.0;
  const DetourResult r = PlanDetour(scene, start, goal, options);
  EXPECT_TRUE(r.status == DetourStatus::kTimeout || r.status == DetourStatus::kApproximate) << ToString(r.status);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.iterations, 20000u);
  EXPECT_FALSE(r.clock_stopped);
  EXPECT_NE(r.message.find("in 20000 iterations"), std::string::npos) << r.message;
  const DetourResult again = PlanDetour(scene, start, goal, options);
  EXPECT_EQ(again.status, r.status);
  EXPECT_EQ(again.message, r.message);
}

// The clock is a guard: when it runs out first the search stops there, and the result says so.
TEST(Detour, AClockThatRunsOutBeforeTheBudgetIsReported) {
  const Scene scene = LoadScene("walled_goal.json");
  DetourOptions options;
  options.iterations = 100000000;
  options.time_limit_s = 0.05;
  const auto begin = std::chrono::steady_clock::now();
  const DetourResult r = PlanDetour(scene, {2.5, 1.0, 0.0}, {0.0, 1.0, 3.0}, options);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_TRUE(r.status == DetourStatus::kTimeout || r.status == DetourStatus::kApproximate) << ToString(r.status);
  EXPECT_TRUE(r.clock_stopped);
  EXPECT_LT(r.iterations, options.iterations);
  EXPECT_NE(r.message.find("clock"), std::string::npos) << r.message;
  EXPECT_LT(elapsed, 60.0);  // not the budget's hours
}

// The attempts share one budget, and the detour is the same whether the clock's guard is 1 s or
// 10 minutes: what the attempts used is what decides.
TEST(Detour, TheAttemptsShareOneBudgetAndTheClockDoesNotChooseTheDetour) {
  const Scene scene;
  const Vec3 a{1.06, 1.5, 1.06}, b{-1.06, 1.5, -1.06};
  DetourOptions options;
  options.seed = 5;
  const DetourResult first = PlanDetour(scene, a, b, options);
  ASSERT_EQ(first.status, DetourStatus::kFound) << first.message;
  EXPECT_FALSE(first.clock_stopped);
  EXPECT_GE(first.iterations, static_cast<unsigned>(options.attempts));  // at least one each
  DetourOptions patient = options;
  patient.time_limit_s = 600.0;
  EXPECT_EQ(PlanDetour(scene, a, b, patient).path, first.path);
  // Just the iterations the attempts used: the same detour; a budget the first attempt alone
  // cannot finish in: none.
  DetourOptions exact = options;
  exact.iterations = first.iterations;
  const DetourResult same = PlanDetour(scene, a, b, exact);
  EXPECT_EQ(same.path, first.path);
  EXPECT_EQ(same.iterations, first.iterations);
}

// Regression: an end the tether-coordinate space did not hold (a contact plan's point below its
// virtual reel, where the elevation bound was 0) left OMPL waiting for a valid goal sample, 5 ms a
// time, until the clock ran out: 10 s per detour with an iteration budget, 0.3 s with the old
// clock.  Now it is reported at once; and below a reel above the floor the space reaches down to
// the singular cone about the downward vertical, so such a detour is planned.
TEST(Detour, BelowAVirtualReelTheSpaceReachesDownToItsLowerCone) {
  ConfigureOmpl(2);
  Scene about;                // the scene seen from a contact 3 m up
  about.min_height_m = -2.7;  // the floor's 0.3 m, less the reel's height
  about.obstacles = {Obstacle::Box({-0.5, -2.5, 1.5}, {0.5, -0.2, 2.5})};
  const Vec3 a{-1.0, -1.2, 2.0}, b{1.0, -1.2, 2.0};  // below the reel, either side of the box
  ASSERT_FALSE(CheckPoint(about, a));
  ASSERT_FALSE(CheckPoint(about, b));
  ASSERT_TRUE(CheckMotion(about, a, b));
  DetourOptions options;
  options.seed = 3;
  const DetourResult r = PlanDetour(about, a, b, options);
  ASSERT_EQ(r.status, DetourStatus::kFound) << r.message;
  EXPECT_EQ(ViolationsEveryCentimetre(about, r.path), 0);
  // Straight below the reel, inside the lower cone: outside the space, said at once.
  const Vec3 under{0.05, -2.0, 0.0};
  ASSERT_FALSE(CheckPoint(about, under));
  const DetourResult inside = PlanDetour(about, a, under, options);
  EXPECT_EQ(inside.status, DetourStatus::kInvalidGoal) << inside.message;
  EXPECT_EQ(inside.iterations, 0u);
  EXPECT_NE(inside.message.find("outside the planner's state space"), std::string::npos) << inside.message;
}

TEST(Detour, InvalidEndsAreReportedNotPlanned) {
  const Scene scene;
  EXPECT_EQ(PlanDetour(scene, {0.0, 2.0, 0.0}, {1.0, 1.0, 1.0}, {}).status, DetourStatus::kInvalidStart);
  EXPECT_EQ(PlanDetour(scene, {1.0, 1.0, 1.0}, {0.0, 0.1, 1.0}, {}).status, DetourStatus::kInvalidGoal);
}

TEST(Detour, PapersPath2GoesAroundTheCone) {
  ConfigureOmpl(1);
  const Scene scene;
  const Vec3 a{1.06, 1.5, 1.06}, b{-1.06, 1.5, -1.06};
  ASSERT_TRUE(CheckMotion(scene, a, b));  // the straight line crosses the cone
  for (PlannerKind k :
       {PlannerKind::kRRTConnect, PlannerKind::kRRTstar, PlannerKind::kBITstar, PlannerKind::kPRMstar}) {
    DetourOptions options;
    options.planner = k;
    const DetourResult r = PlanDetour(scene, a, b, options);
    ASSERT_EQ(r.status, DetourStatus::kFound) << ToString(k) << ": " << r.message;
    EXPECT_GE(r.path.size(), 3u);
    EXPECT_EQ(ViolationsEveryCentimetre(scene, r.path), 0);
    // Every point keeps out of the cone; and the detour is not absurdly long (straight: 3.0 m).
    EXPECT_LT(model::ArcLength(r.path), 6.0) << ToString(k);
  }
}

// Regression: OMPL seeds every generator it makes from one process-wide sequence, so a detour
// depended on how many had been planned before it in the process (bench --suite safety planned
// path 2 with 18 waypoints or 3 depending on the obstacle scenes planned first).
TEST(Detour, SameSeedSameDetourWhateverWasPlannedBefore) {
  const Scene scene;
  const Vec3 a{1.06, 1.5, 1.06}, b{-1.06, 1.5, -1.06};
  // Not PRM*: OMPL's PRM grows its roadmap on one thread while another looks for a solution, and
  // the iterations are counted over both, so its result depends on their interleaving (seen: an
  // approximate solution in 1 of 3 runs of the whole suite on two loaded cores).  Like BIT*'s, its
  // detours are not reproducible (docs/planner.md).
  for (PlannerKind k : {PlannerKind::kRRTConnect, PlannerKind::kRRTstar}) {
    DetourOptions options;
    options.planner = k;
    options.seed = 41;
    // The optimising planners stop by iterations, never by the clock (ASan on a loaded machine
    // ran RRT* out of its 1 s before its 3000 iterations, and the path depended on the load).
    options.optimizing_iterations = 400;
    options.time_limit_s = 120.0;
    const DetourResult first = PlanDetour(scene, a, b, options);
    ASSERT_EQ(first.status, DetourStatus::kFound) << ToString(k);
    DetourOptions other = options;
    other.seed = 42;
    const DetourResult different = PlanDetour(scene, a, b, other);  // and it moves OMPL's sequence on
    ASSERT_EQ(different.status, DetourStatus::kFound) << ToString(k);
    EXPECT_NE(different.path, first.path) << ToString(k) << ": the seed takes effect";
    const DetourResult again = PlanDetour(scene, a, b, options);
    EXPECT_EQ(again.path, first.path) << ToString(k);
  }
}

// RRTConnect's first solutions vary several-fold in length between seeds; the detour is the
// shortest of `attempts`, the first of which is the single attempt's, so it is never longer.
TEST(Detour, ShortestOfItsAttemptsIsKept) {
  const Scene scene = LoadScene("studio_pillar.json");
  model::Rng rng(5);
  int shorter = 0;
  for (int q = 0; q < 20; ++q) {
    const Vec3 a = RandomValidPoint(scene, rng), b = RandomValidPoint(scene, rng);
    DetourOptions one;
    one.attempts = 1;
    one.seed = static_cast<std::uint64_t>(q);
    DetourOptions five = one;
    five.attempts = 5;
    const DetourResult r1 = PlanDetour(scene, a, b, one), r5 = PlanDetour(scene, a, b, five);
    ASSERT_EQ(r1.status, r5.status) << q;
    if (r1.status != DetourStatus::kFound) continue;
    EXPECT_LE(model::ArcLength(r5.path), model::ArcLength(r1.path) + 1e-12) << q;
    shorter += model::ArcLength(r5.path) < model::ArcLength(r1.path) - 1e-9 ? 1 : 0;
  }
  EXPECT_GT(shorter, 0) << "the other attempts never found a shorter detour";
  DetourOptions bad;
  bad.attempts = 0;
  EXPECT_NE(bad.Validate().find("attempts"), std::string::npos);
}

TEST(MakePlan, SameRequestSamePlanTwiceInOneProcess) {
  PlanRequest request;
  request.path = {{1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}};
  request.spacing = ParseSpacingSpec("uniform:0.5");
  request.prediction_trials = 0;
  request.safety.trials = 0;
  request.seed = 3;
  const std::string first = PlanToJson(MakePlan(request).plan);
  PlanRequest other = request;
  other.seed = 4;
  const std::string different = PlanToJson(MakePlan(other).plan);
  EXPECT_NE(different, first);
  EXPECT_EQ(PlanToJson(MakePlan(request).plan), first);
}

TEST(MakePlan, AutoReplacesOnlyTheInvalidLegAndKeepsTheRest) {
  ConfigureOmpl(2);
  PlanRequest request;
  request.path = {{1.5, 1.0, -1.5}, {1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}, {-1.5, 1.0, -1.5}};
  request.spacing = ParseSpacingSpec("uniform:0.5");
  request.prediction_trials = 0;
  const PlanResult result = MakePlan(request);
  const Plan& plan = result.plan;
  ASSERT_EQ(plan.detours.size(), 1u);
  EXPECT_EQ(plan.detours[0].leg, 2);
  EXPECT_EQ(result.warnings.size(), 1u);
  // The valid legs survive as they are: the first two corners and the last two stay consecutive.
  EXPECT_EQ(plan.reference[0], request.path[0]);
  EXPECT_EQ(plan.reference[1], request.path[1]);
  EXPECT_EQ(plan.reference.back(), request.path[3]);
  EXPECT_EQ(plan.reference[plan.reference.size() - 2], request.path[2]);
  EXPECT_FALSE(DenseRecheck(Scene{}, plan.reference));
}

TEST(MakePlan, OnlyTheTetherHitsTheWallAndTheDetourClearsIt) {
  // Behind tether_wall.json's wall, a leg at 2.2 m height and 4 m north: the UAV flies well above
  // the 1 m wall, and the ends' tethers pass beside it, but mid-leg the tether cuts through it.
  ConfigureOmpl(5);
  PlanRequest request;
  request.scene = LoadScene("tether_wall.json");
  request.path = {{-5.0, 2.2, 4.0}, {5.0, 2.2, 4.0}};
  request.spacing = ParseSpacingSpec("uniform:1");
  request.prediction_trials = 0;
  for (double t = 0; t <= 1.0; t += 0.01)
    ASSERT_GT(request.scene.obstacles[0].Distance(request.path[0] + t * (request.path[1] - request.path[0])),
              request.scene.uav_radius_m);
  const auto broken = CheckMotion(request.scene, request.path[0], request.path[1]);
  ASSERT_TRUE(broken);
  EXPECT_EQ(broken->kind, Violation::Kind::kTether);
  const Plan plan = MakePlan(request).plan;
  ASSERT_EQ(plan.detours.size(), 1u);
  EXPECT_EQ(ViolationsEveryCentimetre(request.scene, plan.reference), 0);
  EXPECT_FALSE(DenseRecheck(request.scene, plan.reference));
}

TEST(MakePlan, WaypointInsideTheConeIsInfeasibleWithAuto) {
  PlanRequest request;
  request.path = {{1.0, 1.0, 1.0}, {0.05, 2.0, 0.05}};
  request.spacing = ParseSpacingSpec("uniform:1");
  try {
    MakePlan(request);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInfeasible);
    EXPECT_NE(std::string(e.what()).find("inside the singular cone"), std::string::npos) << e.what();
  }
  request.planning = PlanningMode::kOff;  // the paper's way: flown as it is
  EXPECT_NO_THROW(MakePlan(request));
}

TEST(MakePlan, UnreachableGoalIsNoPlanExit4) {
  ConfigureOmpl(9);
  PlanRequest request;
  request.scene = LoadScene("walled_goal.json");
  request.path = {{2.5, 1.0, 0.0}, {0.0, 1.0, 3.0}};
  request.spacing = ParseSpacingSpec("uniform:1");
  request.detour.time_limit_s = 0.2;
  try {
    MakePlan(request);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNoPlan);
    EXPECT_EQ(ExitCode(e.kind()), 4);
  }
}

}  // namespace
}  // namespace tetherplan::planner
