#include "tetherplan/planner/motion_validity.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tetherplan/model/random.hpp"

namespace tetherplan::planner {
namespace {

using model::kDegToRad;

// Brute force: the motion sampled every 1 mm, each sample checked with CheckPoint (which tests
// the straight tether to the point), and the tether triangle as a fan every 1 mm.
bool BruteForceValid(const Scene& s, const Vec3& a, const Vec3& b) {
  const int n = 1 + static_cast<int>((b - a).norm() / 0.001);
  for (int k = 0; k <= n; ++k)
    if (CheckPoint(s, a + (b - a) * (static_cast<double>(k) / n))) return false;
  return true;
}

Vec3 RandomPoint(model::Rng& rng, double max_l = 4.0) {
  return model::ToCartesian({0.6 + (max_l - 0.6) * rng.Uniform01(), (2.0 + 86.0 * rng.Uniform01()) * kDegToRad,
                             model::WrapAngle(6.2832 * rng.Uniform01())});
}

TEST(SegmentEntersCone, AgreesWithDenseSampling) {
  Scene s;
  model::Rng rng(17);
  int entering = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 a = RandomPoint(rng), b = RandomPoint(rng);
    bool sampled = false;
    for (int k = 0; k <= 2000 && !sampled; ++k) sampled = s.cone().Contains(a + (b - a) * (k / 2000.0));
    const bool exact = SegmentEntersCone(s, a, b);
    entering += exact;
    // Exact may see a sliver between samples; it must never miss what sampling sees.
    if (sampled) {
      ASSERT_TRUE(exact) << i;
    }
  }
  EXPECT_GT(entering, 1000);
}

TEST(CheckMotion, NeverPassesWhatBruteForceRejects) {
  // Random boxes and cylinders, random motions: CheckMotion is conservative.
  model::Rng rng(23);
  int agree_valid = 0, conservative = 0;
  for (int scene_i = 0; scene_i < 40; ++scene_i) {
    Scene s;
    const Vec3 c = RandomPoint(rng, 3.0);
    const Vec3 lo = c - Vec3(0.2 + 0.3 * rng.Uniform01(), 0.2 + 0.3 * rng.Uniform01(), 0.2 + 0.3 * rng.Uniform01());
    const Vec3 hi = c + Vec3(0.2 + 0.3 * rng.Uniform01(), 0.2 + 0.3 * rng.Uniform01(), 0.2 + 0.3 * rng.Uniform01());
    s.obstacles.push_back(Obstacle::Box(lo, hi));
    Vec3 base = RandomPoint(rng, 3.0);
    base.y() = 0.0;
    const double radius = 0.2 + 0.3 * rng.Uniform01();
    s.obstacles.push_back(Obstacle::Cylinder(base, radius, 0.5 + 2.0 * rng.Uniform01()));
    for (int i = 0; i < 50; ++i) {
      const Vec3 a = RandomPoint(rng),
                 b = a + 1.5 * Vec3(rng.StandardNormal(), 0.3 * rng.StandardNormal(), rng.StandardNormal());
      const bool fast = !CheckMotion(s, a, b);
      const bool brute = BruteForceValid(s, a, b);
      if (fast) {
        ASSERT_TRUE(brute) << "scene " << scene_i << " motion " << i;
      }
      agree_valid += fast && brute;
      conservative += !fast && brute;
    }
  }
  // Conservative, but not uselessly so: it rejects few motions that brute force accepts.
  EXPECT_GT(agree_valid, 300);
  EXPECT_LT(conservative, agree_valid / 10 + 5);
}

TEST(CheckMotion, TetherSweepHitsABoxThatNeitherEndsTetherTouches) {
  // A box between the reel and the middle of a motion: both ends' tethers pass beside it, the
  // UAV's path is far from it, but the tether sweeps through it mid-motion.
  Scene s;
  Obstacle box;
  box.min = {-0.15, 0.6, 1.4};  // around the middle tether's crossing of z = 1.5 at y = 0.75
  box.max = {0.15, 0.9, 1.6};
  s.obstacles.push_back(box);
  const Vec3 a{-2.0, 1.5, 3.0}, b{2.0, 1.5, 3.0};
  ASSERT_FALSE(CheckPoint(s, a));
  ASSERT_FALSE(CheckPoint(s, b));
  for (double t = 0; t <= 1.0; t += 0.01) ASSERT_GT(box.Distance(a + t * (b - a)), s.uav_radius_m);
  const auto v = CheckMotion(s, a, b);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->kind, Violation::Kind::kTether);
}

TEST(CheckMotion, LimitsAlongTheSegment) {
  Scene s;
  // Through the reel's neighbourhood: both ends at 1 m, the middle at 0.1 m < min_length.
  const auto v = CheckMotion(s, {-1.0, 0.4, 0.0}, {1.0, 0.4, 0.0});
  ASSERT_TRUE(v);
  EXPECT_EQ(v->kind, Violation::Kind::kMinLength);
  // Over the apex: the cone.
  const auto c = CheckMotion(s, {1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06});
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, Violation::Kind::kSingularCone);
  EXPECT_FALSE(CheckMotion(s, {1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}));
}

// Regression (found by benchmarks/reachability.cpp): a goal 0.2505 m from a box is a valid point
// (CheckPoint: the sphere of 0.25 m clears it), but a motion keeps 1 mm more, and its message read
// "within 0.2505 m of obstacles[0] < uav_radius 0.25 m".  It now names the tolerance.
TEST(CheckMotion, AMotionIntoTheContactToleranceNamesIt) {
  Scene s;
  s.obstacles.push_back(Obstacle::Box({1.0, 0.0, 1.0}, {2.0, 1.0, 2.0}));
  const Vec3 goal(0.7495, 0.5, 1.5);  // 0.2505 m from the box's face x = 1
  EXPECT_FALSE(CheckPoint(s, goal));
  const auto v = CheckMotion(s, {-0.5, 0.5, 1.5}, goal);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->kind, Violation::Kind::kObstacle);
  EXPECT_NE(v->message.find("contact tolerance 0.001 m"), std::string::npos) << v->message;
  // A motion that does reach into the sphere's radius keeps the plain message.
  const auto w = CheckMotion(s, {-0.5, 0.5, 1.5}, {0.8, 0.5, 1.5});
  ASSERT_TRUE(w);
  EXPECT_EQ(w->message.find("tolerance"), std::string::npos) << w->message;
}

TEST(DenseRecheck, FindsTheFirstFailureAlongThePath) {
  Scene s;
  const auto f = DenseRecheck(s, {{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {0.0, 1.0, 1.5}, {0.0, 1.0, -1.5}});
  ASSERT_TRUE(f);
  // The last leg passes at 1 m height over the reel, entering the cone at |z| = tan(10 deg).
  EXPECT_NEAR(f->arc_length_m, 3.0 + 1.5 + 1.5 - std::tan(10.0 * kDegToRad), 0.02);
  EXPECT_EQ(f->violation.kind, Violation::Kind::kSingularCone);
}

}  // namespace
}  // namespace tetherplan::planner
