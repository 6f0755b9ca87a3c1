#include "tetherplan/planner/scene.hpp"

#include <gtest/gtest.h>

#include "tetherplan/model/error.hpp"

namespace tetherplan::planner {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseSceneJson(text, "scene.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kMalformedInput);
    return e.what();
  }
  return "accepted";
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(Scene, DefaultsAreTheContractsAndValid) {
  const Scene s = ParseSceneJson("{}", "scene.json");
  EXPECT_EQ(s.min_length_m, 0.5);
  EXPECT_EQ(s.max_length_m, 45.0);
  EXPECT_EQ(s.singular_cone_half_angle_deg, 10.0);
  EXPECT_EQ(s.min_height_m, 0.3);
  EXPECT_EQ(s.uav_radius_m, 0.25);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.Validate(), "");
}

TEST(Scene, ParsesObstacles) {
  const Scene s = ParseSceneJson(R"({"tether": {"min_length": 1, "max_length": 10},
    "obstacles": [{"type": "box", "min": [0,0,0], "max": [1,1,1]},
                  {"type": "cylinder", "base": [2,0,2], "radius": 0.5, "height": 2}]})",
                                 "scene.json");
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[1].type, Obstacle::Type::kCylinder);
  EXPECT_EQ(s.max_length_m, 10.0);
}

TEST(Scene, MalformedScenesNameTheKey) {
  EXPECT_TRUE(Contains(ErrorOf(R"({"tether": {"min_length": 5, "max_length": 2}})"), "tether.max_length = 2"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"uav_radius": -0.1})"), "uav_radius = -0.1"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"uav_radios": 0.1})"), "unknown key \"uav_radios\""));
  EXPECT_TRUE(Contains(ErrorOf(R"({"min_height": "low"})"), "\"min_height\" must be a number"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"tether": {"len": 1}})"), "unknown key \"tether.len\""));
  EXPECT_TRUE(Contains(ErrorOf(R"({"obstacles": [{"type": "sphere"}]})"), "obstacles[0].type"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"obstacles": [{"type": "box", "min": [0,0,0], "max": [1,0,1]}]})"),
                       "obstacles[0].min[1] = 0 must be < max[1] = 0"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"obstacles": [{"type": "cylinder", "base": [0,0,0], "radius": 0, "height": 1}]})"),
                       "obstacles[0].radius = 0"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"singular_cone_half_angle_deg": 90})"), "singular_cone_half_angle_deg = 90"));
  EXPECT_TRUE(Contains(ErrorOf("[]"), "JSON object"));
  EXPECT_TRUE(Contains(ErrorOf("{\"tether\": "), "invalid JSON"));
}

TEST(CheckPoint, EveryLimitJustInsideAndJustOutside) {
  const Scene s;
  const double eps = 1e-9;
  auto kind = [&](const Vec3& p) {
    auto v = CheckPoint(s, p);
    return v ? static_cast<int>(v->kind) : -1;
  };
  EXPECT_EQ(kind({0.0, 1.0, 45.0 - 1.0 - eps}), -1);
  EXPECT_EQ(kind(Vec3(0.0, 1.0, 45.0).normalized() * (45.0 + eps)), static_cast<int>(Violation::Kind::kMaxLength));
  EXPECT_EQ(kind(Vec3(0.0, 0.4, 0.3).normalized() * (0.5 + eps)), -1);
  EXPECT_EQ(kind(Vec3(0.0, 0.4, 0.3).normalized() * (0.5 - 1e-6)), static_cast<int>(Violation::Kind::kMinLength));
  EXPECT_EQ(kind({0.0, 0.3, 2.0}), -1);
  EXPECT_EQ(kind({0.0, 0.3 - eps, 2.0}), static_cast<int>(Violation::Kind::kMinHeight));
  const double edge = s.cone().EdgeElevation();
  EXPECT_EQ(kind(model::ToCartesian({2.0, edge - 1e-6, 0.3})), -1);
  EXPECT_EQ(kind(model::ToCartesian({2.0, edge + 1e-6, 0.3})), static_cast<int>(Violation::Kind::kSingularCone));
  EXPECT_EQ(CheckPoint(s, {0.0, 2.0, 0.0}, /*check_cone=*/false), std::nullopt);
  const auto v = CheckPoint(s, {0.0, 1.0, 52.3});
  ASSERT_TRUE(v);
  EXPECT_EQ(v->message, "waypoint needs tether length 52.31 m > max_length 45 m");
}

TEST(CheckPoint, UavSphereAgainstObstacles) {
  Scene s;
  Obstacle box;
  box.min = {-0.5, 0.0, 2.0};
  box.max = {0.5, 1.0, 3.0};
  s.obstacles.push_back(box);
  EXPECT_EQ(CheckPoint(s, {0.0, 1.25 + 1e-9, 2.5}), std::nullopt);  // the sphere just clears the top
  const auto v = CheckPoint(s, {0.0, 1.25 - 1e-6, 2.5});
  ASSERT_TRUE(v);
  EXPECT_EQ(v->kind, Violation::Kind::kObstacle);
}

TEST(CheckPoint, TetherThroughABoxIsInvalidWhenTheUavIsClear) {
  // The UAV is well behind the box, but the straight tether from the reel passes through it.
  Scene s;
  Obstacle box;
  box.min = {-0.3, 0.0, 1.0};
  box.max = {0.3, 1.5, 1.4};
  s.obstacles.push_back(box);
  const Vec3 behind{0.0, 2.0, 4.0};
  EXPECT_GT(box.Distance(behind), s.uav_radius_m);
  const auto v = CheckPoint(s, behind);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->kind, Violation::Kind::kTether);
  // High enough that the tether passes over the box: valid.
  EXPECT_EQ(CheckPoint(s, {0.0, 7.0, 4.0}), std::nullopt);
}

TEST(Obstacle, CylinderDistanceAndSegment) {
  const Obstacle c = Obstacle::Cylinder({2.0, 0.0, 0.0}, 0.5, 2.0);
  EXPECT_NEAR(c.Distance({3.0, 1.0, 0.0}), 0.5, 1e-12);
  EXPECT_NEAR(c.Distance({2.0, 3.0, 0.0}), 1.0, 1e-12);
  EXPECT_EQ(c.Distance({2.1, 1.0, 0.1}), 0.0);
  EXPECT_TRUE(c.IntersectsSegment({0, 1, 0}, {4, 1, 0}));
  EXPECT_FALSE(c.IntersectsSegment({0, 3, 0}, {4, 3, 0}));    // above
  EXPECT_FALSE(c.IntersectsSegment({0, 1, 1}, {4, 1, 1}));    // beside
  EXPECT_TRUE(c.IntersectsSegment({2, 3, 0}, {2, -1, 0}));    // through the caps
  EXPECT_FALSE(c.IntersectsSegment({0, 1, 0}, {1.4, 1, 0}));  // stops short
}

}  // namespace
}  // namespace tetherplan::planner
