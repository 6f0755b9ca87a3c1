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
