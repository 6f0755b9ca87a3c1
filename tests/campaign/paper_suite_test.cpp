// The embedded paper paths are the ones in data/paths/ and give the paper's waypoint counts.
#include "tetherplan/campaign/suites.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::campaign {
namespace {

TEST(PaperSuite, EmbeddedPathsMatchTheDataFiles) {
  const char* root = std::getenv("TETHERPLAN_SOURCE_DIR");
  ASSERT_NE(root, nullptr);
  for (const campaign::PaperPath& p : campaign::PaperPaths()) {
    const model::Polyline file = planner::ReadPathFile(std::string(root) + "/data/paths/" + p.name + ".csv");
    ASSERT_EQ(file.size(), p.corners.size()) << p.name;
    for (std::size_t i = 0; i < file.size(); ++i) EXPECT_EQ(file[i], p.corners[i]) << p.name << " " << i;
  }
}

TEST(PaperSuite, UniformSpacingGivesThePapersCounts) {
  for (const campaign::PaperPath& p : campaign::PaperPaths())
    for (std::size_t i = 0; i < campaign::PaperIntervals().size(); ++i)
      EXPECT_EQ(static_cast<int>(planner::UniformSpacing(p.corners, campaign::PaperIntervals()[i]).size()),
                p.paper_waypoint_counts[i])
          << p.name << " at " << campaign::PaperIntervals()[i];
}

TEST(PaperSuite, Path1GeometryAsThePaperDescribesIt) {
  const auto& c = campaign::PaperPaths()[0].corners;
  // 3 m horizontal leg; start and turn at the same tether length; a 90 deg turn; an ascending
  // leg with a 3 m horizontal projection ending slightly longer.
  EXPECT_NEAR((c[1] - c[0]).norm(), 3.0, 1e-12);
  EXPECT_EQ(c[0].y(), c[1].y());
  EXPECT_NEAR(c[0].norm(), c[1].norm(), 1e-12);
  EXPECT_NEAR((c[1] - c[0]).dot(c[2] - c[1]), 0.0, 1e-12);
  EXPECT_NEAR(std::hypot(c[2].x() - c[1].x(), c[2].z() - c[1].z()), 3.0, 1e-12);
  EXPECT_GT(c[2].y(), c[1].y());
  EXPECT_GT(c[2].norm(), c[1].norm());
  // Path 2 is 3 m long, horizontal, and passes over the reel.
  const auto& d = campaign::PaperPaths()[1].corners;
  EXPECT_NEAR((d[1] - d[0]).norm(), 3.0, 0.01);
  EXPECT_EQ(d[0].y(), d[1].y());
  EXPECT_NEAR((0.5 * (d[0] + d[1])).x(), 0.0, 1e-12);
}

}  // namespace
}  // namespace tetherplan::campaign
