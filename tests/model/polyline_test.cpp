#include "tetherplan/model/polyline.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace tetherplan::model
