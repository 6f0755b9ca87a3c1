#include "tetherplan/planner/plan.hpp"

#include <gtest/gtest.h>

#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::planner {
namespace {

PlanRequest Path2Request() {
  PlanRequest r;
  r.path = {{1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}};
  r.spacing = ParseSpacingSpec("uniform:0.5");
  r.planning = PlanningMode::kOff;
  r.seed = 4;
  return r;
}

TEST(Plan, JsonRoundTripIsByteStable) {
  const PlanResult result = MakePlan(Path2Request());
  const std::string json = PlanToJson(result.plan);
  const Plan back = ParsePlanJson(json, "plan.json");
  EXPECT_EQ(PlanToJson(back), json);
  ASSERT_EQ(back.waypoints.size(), 7u);
  EXPECT_EQ(back.waypoints[3].position, result.plan.waypoints[3].position);
  EXPECT_EQ(back.spacing.kind, SpacingSpec::Kind::kUniform);
  EXPECT_EQ(MakePlan(Path2Request()).plan.predicted.cross_track_error_m, result.plan.predicted.cross_track_error_m);
}

// A plan is input too (issue 9): a typo must not fall back to a default silently, and redundant
// fields that disagree with x, y, z are an error, not a guess.
TEST(Plan, UnknownKeysAndDisagreeingTetherCoordinatesAreRejected) {
  auto message = [](const std::string& waypoint) {
    try {
      ParsePlanJson(R"({"format": "tetherplan-plan", "version": 1, "waypoints": [)" + waypoint +
                        R"(, {"x": 1, "y": 1, "z": 2}]})",
                    "plan.json");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(R"({"x": 1, "y": 1, "z": 1, "acceptance_radis": 0.8})").find("unknown key \"waypoints[0].acceptance_radis\""),
            std::string::npos);
  // (1, 1, 1): L = sqrt(3) = 1.7320508..., elevation asin(1/sqrt 3) = 0.6154797..., azimuth pi/4.
  EXPECT_EQ(message(R"({"x": 1, "y": 1, "z": 1, "length": 1.7320508, "elevation": 0.6154797, "azimuth": 0.7853982})"),
            "accepted");  // within 1e-6: just inside
  EXPECT_NE(message(R"({"x": 1, "y": 1, "z": 1, "length": 1.7320528})").find("disagrees with the length"),
            std::string::npos);  // 2e-6 off: just outside
  EXPECT_NE(message(R"({"x": 1, "y": 1, "z": 1, "elevation": 0.62})").find("waypoints[0].elevation"), std::string::npos);
  EXPECT_NE(message(R"({"x": 1, "y": 1, "z": 1, "azimuth": -2.356})").find("disagrees with the azimuth"),
            std::string::npos);
  // The azimuth wraps: pi/4 - 2 pi is the same azimuth; above the reel any azimuth agrees.
  EXPECT_EQ(message(R"({"x": 1, "y": 1, "z": 1, "azimuth": -5.497787143782138})"), "accepted");
  EXPECT_EQ(message(R"({"x": 0, "y": 2, "z": 0, "azimuth": 1.0})"), "accepted");
  try {
    ParsePlanJson(R"({"format": "tetherplan-plan", "version": 1, "wayponts": []})", "plan.json");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key \"wayponts\""), std::string::npos);
  }
}

TEST(Plan, WaypointsAreCheckedAgainstTheScenesAndThePlantsLimits) {
  auto plan_through = [](const Vec3& p) {
    Plan plan;
    control::Waypoint a, b;
    a.position = {1, 1, 1};
    b.position = p;
    plan.waypoints = {a, b};
    return plan;
  };
  const Scene scene;
  const model::PlantParams plant;
  EXPECT_NO_THROW(CheckPlanWithinLimits(plan_through({0, 1, 44.98}), scene, plant, "p.json"));  // L 44.99: inside
  try {
    CheckPlanWithinLimits(plan_through({0, 1, 100}), scene, plant, "p.json");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInfeasible);
    EXPECT_NE(std::string(e.what()).find("p.json: waypoints[1]"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("> max_length 45 m"), std::string::npos);
  }
  EXPECT_THROW(CheckPlanWithinLimits(plan_through({2, -5, 0}), scene, plant, "p.json"), Error);  // below the ground
  EXPECT_NO_THROW(CheckPlanWithinLimits(plan_through({2, 0.3, 0}), scene, plant, "p.json"));  // at min_height
  model::PlantParams short_reel;
  short_reel.max_length_m = 10.0;
  try {
    CheckPlanWithinLimits(plan_through({0, 1, 12}), scene, short_reel, "p.json");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the plant's max_length_m 10 m"), std::string::npos);
  }
  // The cone is not a waypoint limit of a plan (the paper flew path 2 over the reel).
  EXPECT_NO_THROW(CheckPlanWithinLimits(plan_through({0, 2, 0}), scene, plant, "p.json"));
}

TEST(Plan, CompositeFliesLegsNearTheConeWithPositionControl) {
  const Plan plan = MakePlan(Path2Request()).plan;
  // Path 2 crosses the apex at its middle: the legs next to it are position legs, the outer
  // ones velocity legs.
  EXPECT_EQ(plan.waypoints[1].mode, control::Primitive::kVelocity);
  EXPECT_EQ(plan.waypoints[3].mode, control::Primitive::kPosition);
  EXPECT_EQ(plan.waypoints[4].mode, control::Primitive::kPosition);
  EXPECT_EQ(plan.waypoints[6].mode, control::Primitive::kVelocity);
}

TEST(Plan, MalformedPlansNameTheKey) {
  auto message = [](const std::string& text) {
    try {
      ParsePlanJson(text, "plan.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(R"({"format": "other", "version": 1})").find("\"format\""), std::string::npos);
  EXPECT_NE(message(R"({"format": "tetherplan-plan", "version": 2})").find("\"version\" = 2"), std::string::npos);
  EXPECT_NE(message(R"({"format": "tetherplan-plan", "version": 1, "waypoints": [{"x":1,"y":1,"z":1},{"x":1,"y":1}]})")
                .find("waypoints[1].z"),
            std::string::npos);
  EXPECT_NE(
      message(
          R"({"format": "tetherplan-plan", "version": 1, "waypoints": [{"x":1,"y":1,"z":1,"mode":"fly"},{"x":1,"y":1,"z":2}]})")
          .find("waypoints[0].mode"),
      std::string::npos);
  EXPECT_NE(
      message(
          R"({"format": "tetherplan-plan", "version": 1, "waypoints": [{"x":1,"y":1,"z":1,"speed":0},{"x":1,"y":1,"z":2}]})")
          .find("speed"),
      std::string::npos);
}

TEST(MakePlan, WaypointBeyondTheTetherIsInfeasibleWithValueAndLimit) {
  PlanRequest r = Path2Request();
  r.path.push_back({0.0, 1.0, 52.3});
  try {
    MakePlan(r);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInfeasible);
    EXPECT_NE(
        std::string(e.what()).find("waypoint 3 (0, 1, 52.3): waypoint needs tether length 52.31 m > max_length 45 m"),
        std::string::npos)
        << e.what();
  }
}

TEST(MakePlan, DuplicatePointsAreMergedWithAWarning) {
  PlanRequest r = Path2Request();
  r.path.insert(r.path.begin() + 1, r.path.front());
  const PlanResult result = MakePlan(r);
  ASSERT_EQ(result.warnings.size(), 1u);
  EXPECT_EQ(result.plan.reference.size(), 2u);
}

}  // namespace
}  // namespace tetherplan::planner
