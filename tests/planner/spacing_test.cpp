#include "tetherplan/planner/spacing.hpp"

#include <gtest/gtest.h>

#include "tetherplan/model/error.hpp"

namespace tetherplan::planner {
namespace {

const model::Polyline kPath1{{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}};
const model::Polyline kPath2{{1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}};

TEST(UniformSpacing, ThePapersWaypointCounts) {
  const double intervals[] = {0.2, 0.5, 1.0, 1.5, 3.0};
  const std::size_t path1[] = {31, 13, 7, 5, 3};
  const std::size_t path2[] = {16, 7, 4, 3, 2};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(UniformSpacing(kPath1, intervals[i]).size(), path1[i]) << intervals[i];
    EXPECT_EQ(UniformSpacing(kPath2, intervals[i]).size(), path2[i]) << intervals[i];
  }
}

TEST(UniformSpacing, KeepsCornersExactlyAndSplitsEqually) {
  const model::Polyline p = UniformSpacing(kPath1, 1.0);
  EXPECT_EQ(p[0], kPath1[0]);
  EXPECT_EQ(p[3], kPath1[1]);
  EXPECT_EQ(p[6], kPath1[2]);
  EXPECT_NEAR((p[1] - p[0]).norm(), 1.0, 1e-12);
  EXPECT_NEAR((p[5] - p[4]).norm(), (p[4] - p[3]).norm(), 1e-12);
}

TEST(UniformSpacing, VerticalLegUsesItsThreeDimensionalLength) {
  EXPECT_EQ(UniformParts({1, 1, 1}, {1, 3, 1}, 0.5), 4);
  EXPECT_EQ(UniformParts({1, 1, 1}, {1.01, 1, 1}, 3.0), 1);  // max(1, round(..))
}

TEST(MergeNearDuplicates, MergesAndKeepsTheEnd) {
  model::Polyline p{{0, 1, 0}, {0, 1, 0}, {1, 1, 0}, {1, 1, 1e-9}};
  const std::vector<int> dropped = MergeNearDuplicates(p);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.back(), model::Vec3(1, 1, 1e-9));
  EXPECT_EQ(dropped.size(), 2u);
}

TEST(SpacingSpec, ParsesAndRejects) {
  EXPECT_EQ(ParseSpacingSpec("optimized").kind, SpacingSpec::Kind::kOptimized);
  const SpacingSpec s = ParseSpacingSpec("uniform:0.5");
  EXPECT_EQ(s.kind, SpacingSpec::Kind::kUniform);
  EXPECT_EQ(s.interval_m, 0.5);
  EXPECT_EQ(ParseSpacingSpec("uniform:0.01").interval_m, 0.01);  // the limit, just inside
  for (const char* bad : {"uniform:", "uniform:0", "uniform:-1", "uniform:nan", "uniform:0.0099", "uniform", "dense"}) {
    try {
      ParseSpacingSpec(bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage) << bad;
    }
  }
}

}  // namespace
}  // namespace tetherplan::planner
