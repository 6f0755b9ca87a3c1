#include "tetherplan/model/polyline.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "tetherplan/model/random.hpp"

namespace tetherplan::model {
namespace {

TEST(Polyline, ResampleKeepsStepAndEnds) {
  const Polyline line{{0, 0, 0}, {1, 0, 0}, {1, 0, 0.25}};
  const Polyline r = ResampleByArcLength(line, 0.1);
  ASSERT_EQ(r.size(), 14u);  // 0, 0.1, ..., 1.2 and the end at 1.25
  for (std::size_t i = 1; i + 1 < r.size(); ++i) EXPECT_NEAR(ArcLength({r[i - 1], r[i]}), 0.1, 1e-12);
  EXPECT_EQ(r.back(), line.back());
  EXPECT_NEAR(ArcLength(line), 1.25, 1e-15);
}

TEST(Polyline, ZeroLengthAndDegenerateInputs) {
  EXPECT_EQ(ResampleByArcLength({{1, 2, 3}, {1, 2, 3}}, 0.1).size(), 1u);
  EXPECT_TRUE(ResampleByArcLength({}, 0.1).empty());
  EXPECT_TRUE(ResampleByArcLength({{0, 0, 0}, {1, 0, 0}}, 0.0).empty());
  EXPECT_NEAR(DistanceToSegment({0, 1, 0}, {0, 0, 0}, {0, 0, 0}), 1.0, 1e-15);
}

TEST(Polyline, DistanceToPolylineUsesTheNearestSegment) {
  const Polyline l{{0, 0, 0}, {2, 0, 0}, {2, 0, 2}};
  EXPECT_NEAR(DistanceToPolyline({1, 0.5, 0}, l), 0.5, 1e-15);
  EXPECT_NEAR(DistanceToPolyline({3, 0, 1}, l), 1.0, 1e-15);
  EXPECT_NEAR(DistanceToPolyline({-1, 0, 0}, l), 1.0, 1e-15);  // beyond the end: the end point
}

// The cross-track error's search (PolylineDistance: warm-started, segments that cannot be nearer
// skipped) gives DistanceToPolyline's value bit for bit: over seeded random polylines of 2 to 150
// points (some points repeated: zero-length segments) and 400 points each, walking along them as
// a flight's samples do and jumping about.
TEST(Polyline, PolylineDistanceIsDistanceToPolylineBitForBit) {
  Rng rng;
  rng.Seed(11);
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); };
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Polyline line;
    const int n = 2 + static_cast<int>(rng.Uniform01() * 149);
    for (int i = 0; i < n; ++i) {
      if (i > 0 && rng.Uniform01() < 0.1)
        line.push_back(line.back());
      else
        line.push_back({u(-8, 8), u(0, 6), u(-8, 8)});
    }
    PolylineDistance distance(line);
    for (int k = 0; k < 400; ++k) {
      const double s = static_cast<double>(k) / 400 * (n - 1);
      const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(s), line.size() - 2);
      const Vec3 on = line[i] + (s - static_cast<double>(i)) * (line[i + 1] - line[i]);
      const Vec3 p = rng.Uniform01() < 0.8 ? Vec3(on + Vec3(u(-0.5, 0.5), u(-0.5, 0.5), u(-0.5, 0.5)))
                                           : Vec3(u(-20, 20), u(-5, 10), u(-20, 20));
      const double fast = distance(p), exact = DistanceToPolyline(p, line);
      ASSERT_EQ(std::memcmp(&fast, &exact, sizeof fast), 0)
          << "trial " << trial << " point " << k << ": " << fast << " against " << exact;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 60 * 400);
  // One point and none.
  const Polyline single{Vec3(1, 2, 3)};
  PolylineDistance one(single);
  EXPECT_EQ(one({1, 2, 4}), 1.0);
  const Polyline empty;
  PolylineDistance none(empty);
  EXPECT_TRUE(std::isinf(none({0, 0, 0})));
}

}  // namespace
}  // namespace tetherplan::model
