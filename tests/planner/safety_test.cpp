// Safe flights (issue 9): the tracking margin in the validity checks, its relief at a leg's ends,
// the tail extrapolation behind the margins, and MakePlan's verification and its exit 4.
#include "tetherplan/planner/safety_verification.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/planner/motion_validity.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::planner {
namespace {

constexpr auto Box = &Obstacle::Box;

Obstacle RandomObstacle(model::Rng& rng) {
  Obstacle o;
  if (rng.Uniform01() < 0.5) {
    const Vec3 c(-2.0 + 4.0 * rng.Uniform01(), 0.5 + 2.0 * rng.Uniform01(), -2.0 + 4.0 * rng.Uniform01());
    const Vec3 h(0.1 + 0.5 * rng.Uniform01(), 0.1 + 0.5 * rng.Uniform01(), 0.1 + 0.5 * rng.Uniform01());
    o = Box(c - h, c + h);
  } else {
    const Vec3 base{-2.0 + 4.0 * rng.Uniform01(), 0.0, -2.0 + 4.0 * rng.Uniform01()};
    const double radius = 0.1 + 0.4 * rng.Uniform01();
    o = Obstacle::Cylinder(base, radius, 0.5 + 2.5 * rng.Uniform01());
  }
  return o;
}

Vec3 RandomPoint(model::Rng& rng) {
  return {-3.0 + 6.0 * rng.Uniform01(), 0.3 + 2.7 * rng.Uniform01(), -3.0 + 6.0 * rng.Uniform01()};
}

TEST(TrackingMargin, ReliefGrowsWithTheSlopeFromEachEnd) {
  TrackingMargin m;
  m.margin_m = 0.6;
  m.reliefs = {{Vec3(1, 1, 1), 0.1}, {Vec3(-1, 1, 1), 0.0}};
  m.slope = 0.5;
  EXPECT_DOUBLE_EQ(m.At({1, 1, 1}), 0.1);
  EXPECT_DOUBLE_EQ(m.At({1, 1, 1.4}), 0.1 + 0.5 * 0.4);
  EXPECT_DOUBLE_EQ(m.At({-1, 1, 1}), 0.0);
  EXPECT_DOUBLE_EQ(m.At({0, 5, 5}), 0.6);  // far from both: the full margin
  EXPECT_FALSE(TrackingMargin{}.active());
}

// Never passes a tether that comes closer than margin * s at the fraction s of its length.
TEST(TetherTouches, IsConservativeAgainstTheScaledMargin) {
  model::Rng rng(17);
  int touching = 0;
  for (int k = 0; k < 3000; ++k) {
    const Obstacle o = RandomObstacle(rng);
    const Vec3 p = RandomPoint(rng);
    const double m = 0.8 * rng.Uniform01();
    if (TetherTouches(o, p, m)) {
      ++touching;
      continue;
    }
    for (int i = 0; i <= 400; ++i) {
      const double s = i / 400.0;
      ASSERT_GE(o.Distance(p * s), m * s - 1e-9) << k << " s " << s;
    }
  }
  EXPECT_GT(touching, 100);  // the draw exercises both answers
  // Zero margin is the plain segment test.
  const Obstacle box = Box({-0.4, 0.0, 0.6}, {0.4, 1.8, 1.4});
  EXPECT_TRUE(TetherTouches(box, {0.0, 1.0, 2.0}, 0.0));
  EXPECT_FALSE(TetherTouches(box, {2.0, 1.0, 0.0}, 0.0));
}

// A motion judged valid with a margin keeps the UAV uav_radius + margin from every obstacle and the
// margin outside the cone, at every point (dense samples), and its ends' tethers clear.
TEST(CheckMotion, WithATrackingMarginKeepsTheMarginEverywhere) {
  model::Rng rng(23);
  int valid = 0;
  for (int k = 0; k < 1500; ++k) {
    Scene scene;
    scene.uav_radius_m = 0.2;
    scene.obstacles = {RandomObstacle(rng)};
    scene.tracking.margin_m = 0.6 * rng.Uniform01();
    const Vec3 a = RandomPoint(rng), b = RandomPoint(rng);
    scene.tracking.reliefs = {{a, 0.5 * scene.tracking.margin_m}};
    if (CheckMotion(scene, a, b)) continue;
    ++valid;
    for (int i = 0; i <= 300; ++i) {
      const Vec3 p = a + (b - a) * (i / 300.0);
      const double m = scene.tracking.At(p);
      ASSERT_GE(scene.obstacles[0].Distance(p), scene.uav_radius_m + m - 2e-3) << k;
      ASSERT_GE(scene.cone().SignedDistance(p), m - 2e-3) << k;
    }
  }
  EXPECT_GT(valid, 200);
}

// Contact plans keep more from the obstacles a way's flights touched (TrackingMargin::more_m):
// From(p, i) is the margin with obstacle i's more added, relieved at the ends as At(p) is, and a
// motion valid with it keeps the UAV and its tether that far from obstacle i and the plain margin
// from the others; the first two obstacles of each draw, one asked for more, the other not.
TEST(TrackingMargin, MoreFromOneObstacleIsKeptFromItAloneAndRelievedAtTheEnds) {
  TrackingMargin m;
  m.margin_m = 0.4;
  m.reliefs = {{Vec3(1, 1, 1), 0.1}};
  m.more_m = {0.0, 0.2};
  EXPECT_DOUBLE_EQ(m.From({0, 5, 5}, 0), 0.4);
  EXPECT_DOUBLE_EQ(m.From({0, 5, 5}, 1), 0.6);
  EXPECT_DOUBLE_EQ(m.From({0, 5, 5}, 2), 0.4);   // beyond more_m: none
  EXPECT_DOUBLE_EQ(m.From({0, 5, 5}, -2), 0.4);  // the ground
  EXPECT_DOUBLE_EQ(m.From({1, 1, 1}, 1), 0.1);   // the relieved end
  EXPECT_DOUBLE_EQ(m.From({1, 1, 1.8}, 1), 0.1 + 0.5 * 0.8);
  EXPECT_DOUBLE_EQ(m.MostMore(), 0.2);
  EXPECT_DOUBLE_EQ(TrackingMargin{}.MostMore(), 0.0);

  model::Rng rng(29);
  int valid = 0, refused_by_more = 0;
  for (int k = 0; k < 1500; ++k) {
    Scene scene;
    scene.uav_radius_m = 0.2;
    scene.obstacles = {RandomObstacle(rng), RandomObstacle(rng)};
    scene.tracking.margin_m = 0.1 + 0.4 * rng.Uniform01();
    scene.tracking.more_m = {0.4 * rng.Uniform01(), 0.0};
    const Vec3 a = RandomPoint(rng), b = RandomPoint(rng);
    scene.tracking.reliefs = {{a, 0.5 * scene.tracking.margin_m}};
    if (CheckMotion(scene, a, b)) {
      Scene plain = scene;
      plain.tracking.more_m.clear();
      refused_by_more += !CheckMotion(plain, a, b);
      continue;
    }
    ++valid;
    for (int i = 0; i <= 300; ++i) {
      const Vec3 p = a + (b - a) * (i / 300.0);
      ASSERT_GE(scene.obstacles[0].Distance(p), scene.uav_radius_m + scene.tracking.From(p, 0) - 2e-3) << k;
      ASSERT_GE(scene.obstacles[1].Distance(p), scene.uav_radius_m + scene.tracking.At(p) - 2e-3) << k;
    }
    // The tether to each end: clear of obstacle 0 by its more margin at the tip, scaled down to
    // the reel (TetherTouches is conservative against that).
    for (const Vec3& tip : {a, b})
      for (int i = 0; i <= 200; ++i) {
        const double s = i / 200.0;
        ASSERT_GE(scene.obstacles[0].Distance(tip * s), scene.tracking.From(tip, 0) * s - 1e-9) << k;
      }
  }
  EXPECT_GT(valid, 200);
  EXPECT_GT(refused_by_more, 20);  // the more decides some motions the plain margin passes
}

TEST(InflateScene, KeepsTheLegsOwnEndsValid) {
  // Issue 9's box: the tether to each end passes 0.28 m from the box's edge, so the ends allow a
  // smaller margin than the leg's, and the relief gives them exactly that (with 5 cm to spare).
  Scene scene;
  scene.singular_cone_half_angle_deg = 12.0;
  scene.uav_radius_m = 0.2;
  scene.obstacles = {Box({-0.4, 0.0, 0.6}, {0.4, 1.8, 1.4})};
  const Vec3 a(-1.5, 1, 1), b(1.5, 1, 1);
  for (double margin : {0.1, 0.3, 0.6, 1.0}) {
    const Scene g = InflateScene(scene, margin, a, b);
    EXPECT_DOUBLE_EQ(g.tracking.margin_m, margin);
    ASSERT_EQ(g.tracking.reliefs.size(), 2u);
    EXPECT_FALSE(CheckPoint(g, a)) << margin;
    EXPECT_FALSE(CheckPoint(g, b)) << margin;
    EXPECT_LE(g.tracking.reliefs[0].margin_m, margin);
    // The relief is the largest that keeps the end valid with the slack: a little more breaks it.
    if (g.tracking.reliefs[0].margin_m < margin) {
      Scene more = scene;
      more.tracking.margin_m = g.tracking.reliefs[0].margin_m + 0.06;
      EXPECT_TRUE(CheckPoint(more, a)) << margin;
    }
  }
  // A point 0.45 m beside the box (its tether clear of it) is valid without a margin and invalid
  // with 0.4 m (at least 0.3 m there, 0.6 m from the relieved end b).
  const Scene g = InflateScene(scene, 0.4, a, b);
  EXPECT_FALSE(CheckPoint(scene, {0.85, 1.0, 1.0}));
  EXPECT_TRUE(CheckPoint(g, {0.85, 1.0, 1.0}));
  // Without obstacles the margin still keeps the UAV off the ground: uav_radius + margin above
  // y = 0, just inside and just outside, at a point far from the leg's relieved ends.
  const Scene open = InflateScene(Scene{}, 0.5, {-3.0, 2.0, 3.0}, {3.0, 2.0, 3.0});
  ASSERT_TRUE(open.tracking.active());
  EXPECT_FALSE(CheckPoint(open, {0.0, 0.25 + 0.5 + 0.01, 6.0}));
  const auto low = CheckPoint(open, {0.0, 0.25 + 0.5 - 0.01, 6.0});
  ASSERT_TRUE(low);
  EXPECT_EQ(low->kind, Violation::Kind::kMinHeight);
  EXPECT_NE(low->message.find("above the ground"), std::string::npos) << low->message;
  EXPECT_TRUE(CheckMotion(open, {-1.0, 1.5, 6.0}, {1.0, 0.6, 6.0}));   // dips to 0.6 m mid-way: too low
  EXPECT_FALSE(CheckMotion(open, {-1.0, 1.5, 6.0}, {1.0, 0.8, 6.0}));  // 0.8 m: clear
}


TEST(TailExtrapolation, ReadsAnExponentialTailAndIsNeverInsideTheSample) {
  model::Rng rng(5);
  // An exponential lower tail: v = 1 + 0.1 ln(u), u uniform; the 1e-4 quantile is 1 + 0.1 ln(1e-4).
  const double truth = 1.0 + 0.1 * std::log(1e-4);
  double error = 0.0, bias = 0.0;
  int optimistic = 0;
  for (int rep = 0; rep < 20; ++rep) {
    std::vector<double> v;
    for (int i = 0; i < 200; ++i) v.push_back(1.0 + 0.1 * std::log(1.0 - rng.Uniform01()));
    const double low = TailExtrapolation(v, 1e-4, false);
    const double fitted = TailExtrapolation(v, 1e-4, false, 0.0);
    EXPECT_LE(low, *std::min_element(v.begin(), v.end()));
    EXPECT_LE(low, fitted);  // the bound only ever reads further out
    error += std::abs(fitted - truth) / 20.0;
    bias += (fitted - truth) / 20.0;
    optimistic += low > truth ? 1 : 0;
    std::vector<double> negated;
    for (double x : v) negated.push_back(-x);
    EXPECT_DOUBLE_EQ(TailExtrapolation(negated, 1e-4, true), -low);  // the upper tail, mirrored
  }
  // The truth is 0.92 below the distribution's top and 0.3 beyond the sample's least value: the
  // fit reads it within 0.2, and not on the optimistic side by more than 0.05 on average.
  EXPECT_LT(error, 0.2);
  EXPECT_LT(bias, 0.05);
  // Read with the slope's 95 % upper bound: on the safe side of the truth in most samples (with
  // the fitted slope, about half of them read above it — a slot plan read +0.045 m and touched
  // its wall once in 1000 flights).
  EXPECT_LE(optimistic, 3) << "of 20";
  // A normal sample: the exponential reading is the cautious side of its true quantile.
  std::vector<double> normal;
  for (int i = 0; i < 200; ++i) normal.push_back(1.0 + 0.1 * rng.StandardNormal());
  EXPECT_LT(TailExtrapolation(normal, 3e-5, false), 1.0 - 0.1 * 4.0);
  EXPECT_TRUE(std::isinf(TailExtrapolation({}, 1e-4, false)));
  EXPECT_DOUBLE_EQ(TailExtrapolation({0.3}, 1e-4, false), 0.3);
}

TEST(SafetyOptions, LimitsJustInsideAndJustOutside) {
  SafetyOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.trials = 0;
  EXPECT_EQ(o.Validate(), "");
  o.trials = -1;
  EXPECT_NE(o.Validate().find("--safety-trials -1 must be within [0, 100000]"), std::string::npos);
  o.trials = 100000;
  EXPECT_EQ(o.Validate(), "");
  o.trials = 100001;
  EXPECT_NE(o.Validate(), "");
  o = SafetyOptions{};
  o.tail_probability = 0.0;
  EXPECT_NE(o.Validate(), "");
  o.tail_probability = 1e-9;
  EXPECT_EQ(o.Validate(), "");
  o.tail_probability = 0.51;
  EXPECT_NE(o.Validate(), "");
  o = SafetyOptions{};
  o.max_rounds = 0;
  EXPECT_NE(o.Validate(), "");
}

PlanRequest BoxRequest() {
  PlanRequest r;
  r.path = {{-1.5, 1, 1}, {1.5, 1, 1}};
  r.scene.singular_cone_half_angle_deg = 12.0;
  r.scene.uav_radius_m = 0.2;
  r.scene.obstacles = {Box({-0.4, 0.0, 0.6}, {0.4, 1.8, 1.4})};
  r.spacing = ParseSpacingSpec("uniform:0.5");
  r.prediction_trials = 0;
  return r;
}

// Runs MakePlan on a request that must end in kNoPlan (exit 4); its message.
std::string NoPlanMessage(const PlanRequest& r) {
  try {
    MakePlan(r);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNoPlan);
    return e.what();
  }
  ADD_FAILURE() << "expected kNoPlan";
  return {};
}

TEST(MakePlan, PlanningOffThroughAnObstacleIsNoPlanNamingIt) {
  // Flown as it is, the path goes through the box: the verification's flights collide, and with
  // --planning off there is nothing to re-plan.  Exit 4, the obstacle and the clearance named.
  PlanRequest r = BoxRequest();
  r.planning = PlanningMode::kOff;
  r.safety.trials = 40;
  const std::string m = NoPlanMessage(r);
  EXPECT_NE(m.find("no plan passed its safety verification"), std::string::npos) << m;
  EXPECT_NE(m.find("collided in 40 of 40 flights"), std::string::npos) << m;
  EXPECT_NE(m.find("obstacles[0]"), std::string::npos) << m;
  EXPECT_NE(m.find("least clearance UAV"), std::string::npos) << m;
  EXPECT_NE(m.find("--planning off"), std::string::npos) << m;
}

TEST(MakePlan, SafetyBlockRecordsTheMarginsAndTheFlights) {
  ConfigureOmpl(3);
  PlanRequest r = BoxRequest();
  r.seed = 3;
  const PlanResult result = MakePlan(r);
  const SafetyRecord& s = result.plan.safety;
  ASSERT_TRUE(s.has);
  // 200 flights, or 1000 when the 200 could not decide (the tail passing as fitted, not at its bound).
  EXPECT_TRUE(s.trials == 200 || s.trials == 200 * r.safety.resolve_factor) << s.trials;
  EXPECT_EQ(s.plants, 9);  // the band of 8 and its stressed corner (model::StressedCorner)
  EXPECT_EQ(s.collisions, 0);
  EXPECT_GE(s.rounds, 2);  // the probe's plan, then the plan with margins
  ASSERT_EQ(s.legs.size(), 1u);
  EXPECT_GT(s.legs[0].margin_m, 0.3);
  EXPECT_GT(s.legs[0].clearance_low_m, 0.0);
  EXPECT_GT(s.uav.min, 0.0);
  EXPECT_GT(s.tether.min, 0.0);
  EXPECT_LE(s.uav.min, s.uav.q05);
  EXPECT_LE(s.uav.q05, s.uav.q50);
  // The corners' tethers pass 0.28 m from the box's edge: they are judged on their own (within
  // 1 m of each), the closest any flight came there and its tail, both above zero and below the
  // corner's own clearance (0.28 m: the flights start and end there).
  ASSERT_EQ(s.corners.size(), 2u);
  for (const CornerSafety& c : s.corners) {
    EXPECT_GT(c.clearance_low_m, 0.0) << c.corner;
    EXPECT_LE(c.clearance_low_m, c.clearance_min_m) << c.corner;
    EXPECT_LT(c.clearance_min_m, 0.29) << c.corner;
  }
  EXPECT_EQ(s.corners[1].corner, 2);
  // Written and read back byte for byte; a typo in the block is an error.
  const std::string json = PlanToJson(result.plan);
  EXPECT_EQ(PlanToJson(ParsePlanJson(json, "p.json")), json);
  std::string typo = json;
  typo.replace(typo.find("\"deviation_max_m\""), 17, "\"deviation_maxx_m\"");
  try {
    ParsePlanJson(typo, "p.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    EXPECT_NE(std::string(e.what()).find("safety.legs[0].deviation_maxx_m"), std::string::npos) << e.what();
  }
  std::string corner_typo = json;
  corner_typo.replace(corner_typo.find("\"clearance_min_m\""), 17, "\"clearance_mni_m\"");
  try {
    ParsePlanJson(corner_typo, "p.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("safety.corners[0].clearance_mni_m"), std::string::npos) << e.what();
  }
}

TEST(MakePlan, ObstacleFreePlansAreVerifiedWithoutMargins) {
  PlanRequest r;
  r.path = {{1.5, 1, -1.5}, {1.5, 1, 1.5}, {-1.5, 2, 1.5}};
  r.spacing = ParseSpacingSpec("uniform:0.5");
  r.prediction_trials = 0;
  r.safety.trials = 50;
  const PlanResult result = MakePlan(r);
  const SafetyRecord& s = result.plan.safety;
  EXPECT_EQ(s.trials, 50);
  EXPECT_EQ(s.rounds, 1);
  ASSERT_EQ(s.legs.size(), 2u);
  for (const LegSafety& l : s.legs) {
    EXPECT_EQ(l.margin_m, 0.0);
    EXPECT_GT(l.deviation_m, 0.0);
    EXPECT_TRUE(std::isinf(l.uav_clearance_min_m));
  }
  EXPECT_TRUE(std::isinf(s.uav.min));
  EXPECT_EQ(s.completion_rate, 1.0);
}

// Regression: a leg valid in the real scene but not with its margin, whose detours all time out,
// is kept straight at a reduced (here no) margin for the flights to judge — it used to end in
// "no detour found" although the straight leg needs none.
TEST(MakePlan, LegValidWithoutItsMarginIsKeptWhenNoDetourIsFound) {
  PlanRequest r;
  r.path = {{-2.0, 1.3, 2.2}, {2.0, 1.3, 2.2}};
  r.scene.uav_radius_m = 0.2;
  r.scene.obstacles = {Box({-1.0, 0.0, 2.6}, {1.0, 3.0, 3.0})};  // 0.4 m behind the leg
  r.spacing = ParseSpacingSpec("uniform:0.5");
  r.prediction_trials = 0;
  r.detour.time_limit_s = 1e-9;  // every detour times out
  r.safety.trials = 40;
  ASSERT_FALSE(CheckMotion(r.scene, r.path[0], r.path[1]));
  // Flown straight, 0.2 m of clearance is too little for its flights: exit 4 from the
  // verification, not from the detour.
  const std::string m = NoPlanMessage(r);
  EXPECT_EQ(m.find("no detour found"), std::string::npos) << m;
  EXPECT_NE(m.find("no plan passed its safety verification"), std::string::npos) << m;
  EXPECT_NE(m.find("with margins up to 0.000 m"), std::string::npos) << m;
}

// Issue 9's ground: a path 0.4 m up, every waypoint within the limits (min_height 0.3), came down
// on the ground in 157 of 400 flights, each one reported `completed`, and `plan` wrote it.  Now
// the ground is a collision, and the plan is refused (its corners cannot be moved up).
TEST(MakePlan, APathTooLowForItsFlightsIsRefusedNamingTheGround) {
  PlanRequest r;
  r.path = {{2.0, 0.4, -1.5}, {2.0, 0.4, 1.5}, {-1.0, 0.4, 2.5}};
  r.seed = 1;
  r.spacing = ParseSpacingSpec("uniform:0.5");
  r.prediction_trials = 0;
  const std::string m = NoPlanMessage(r);
  EXPECT_NE(m.find("touched the ground"), std::string::npos) << m;
  // Flown as it is, the same: exit 4, never a plan whose flights hit the ground.
  r.planning = PlanningMode::kOff;
  EXPECT_NE(NoPlanMessage(r).find("touched the ground"), std::string::npos);
}

// Regression: the slot scene of the safety suite (seed 1, the default spacing) was written with a
// 0.58 m margin, its least clearance read +0.045 m at one flight in 33 333 with the tail's fitted
// slope, and it touched the wall twice in 2000 flights of a plant at the band's slow, noisy end.  The
// verification now flies that corner and reads the slope's upper bound: no contact there.
TEST(MakePlan, TheSlotPlanDoesNotTouchItsWallsInTheBandsStressedCorner) {
  ConfigureOmpl(1);
  PlanRequest r;
  r.path = {{-2.0, 1.3, 2.2}, {2.0, 1.3, 2.2}};
  r.seed = 1;
  r.scene.uav_radius_m = 0.2;
  r.scene.obstacles = {Box({-1.0, 0.0, 2.0}, {1.0, 1.0, 2.4}), Box({-1.0, 1.6, 2.0}, {1.0, 3.0, 2.4})};
  const PlanResult result = MakePlan(r);
  EXPECT_EQ(result.plan.safety.plants, 9);
  EXPECT_GT(result.plan.safety.legs.at(0).clearance_low_m, 0.0);
  // data/plants/slow_noisy.json: the corner without its quicker gusts and drift (`simulate
  // --plant data/plants/slow_noisy.json --trials 2000 --seed 5` of the old plan: 2 contacts).
  model::PlantParams slow_noisy = model::StressedCorner(model::PlantParams{}, 0.3);
  slow_noisy.gust_time_constant_s = model::PlantParams{}.gust_time_constant_s;
  slow_noisy.localisation_drift_time_constant_s = model::PlantParams{}.localisation_drift_time_constant_s;
  control::FlightOptions flight = r.flight;
  flight.executor.controller = result.plan.controller;
  const JudgedFlights judged = FlyJudged(result.plan, r.scene, slow_noisy, flight, 2000, 5, false);
  EXPECT_EQ(judged.collisions, 0) << "least clearance UAV " << judged.worst.uav_clearance_m << " m";
}

}  // namespace
}  // namespace tetherplan::planner
