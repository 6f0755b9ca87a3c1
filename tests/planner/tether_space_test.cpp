// The OMPL adapters: the state space passes OMPL's own sanity checks, and the checkers implement
// the contract's scene rules.
#include <gtest/gtest.h>

#include "ompl_tether_space.hpp"
#include "tetherplan/planner/detour.hpp"

namespace tetherplan::planner::internal {
namespace {

TEST(TetherStateSpace, PassesOmplSanityChecks) {
  ConfigureOmpl(1);
  for (double kappa : {10.0, 30.0}) {
    Scene scene;
    scene.singular_cone_half_angle_deg = kappa;
    auto space = std::make_shared<TetherStateSpace>(scene);
    space->setup();
    EXPECT_NO_THROW(space->sanityChecks()) << "kappa " << kappa;
  }
}

TEST(TetherStateSpace, DistanceIsInMetresAndInterpolationIsTheStraightSegment) {
  Scene scene;
  auto space = std::make_shared<TetherStateSpace>(scene);
  ob::ScopedState<> a(space), b(space), m(space);
  space->Set(a.get(), model::ToTether({1.0, 1.0, 1.0}).state);
  space->Set(b.get(), model::ToTether({-1.0, 1.0, 1.0}).state);
  EXPECT_NEAR(space->distance(a.get(), b.get()), 2.0, 1e-12);
  space->interpolate(a.get(), b.get(), 0.5, m.get());
  EXPECT_LE((TetherStateSpace::Position(m.get()) - Vec3(0.0, 1.0, 1.0)).norm(), 1e-12);
  // The bounds carry the limits: length, and elevation up to the cone's edge.
  const auto* rv = space->getSubspace(0)->as<ob::RealVectorStateSpace>();
  EXPECT_EQ(rv->getBounds().high[0], scene.max_length_m);
  EXPECT_NEAR(rv->getBounds().high[1], scene.cone().EdgeElevation(), 1e-15);
}

TEST(TetherValidityChecker, UavClearButTetherThroughABoxIsInvalid) {
  Scene scene;
  Obstacle box;
  box.min = {-0.3, 0.0, 1.0};
  box.max = {0.3, 1.0, 1.3};
  scene.obstacles.push_back(box);
  auto setup = MakeSetup(scene, PlannerKind::kRRTConnect, 1);
  const auto* space = setup->getStateSpace()->as<TetherStateSpace>();
  ob::ScopedState<> behind(setup->getStateSpace()), over(setup->getStateSpace());
  space->Set(behind.get(), model::ToTether({0.0, 2.0, 3.0}).state);  // tether at z=1.15: y=0.77
  space->Set(over.get(), model::ToTether({0.0, 4.0, 3.0}).state);    // tether at z=1.3: y=1.73
  EXPECT_GT(box.Distance({0.0, 2.0, 3.0}), scene.uav_radius_m);
  EXPECT_FALSE(setup->getStateValidityChecker()->isValid(behind.get()));
  EXPECT_TRUE(setup->getStateValidityChecker()->isValid(over.get()));
}

TEST(TetherMotionValidator, RejectsTheSweepAndAcceptsTheClearMotion) {
  Scene scene;
  Obstacle box;
  box.min = {-0.15, 0.6, 1.4};
  box.max = {0.15, 0.9, 1.6};
  scene.obstacles.push_back(box);
  auto setup = MakeSetup(scene, PlannerKind::kRRTConnect, 1);
  const auto* space = setup->getStateSpace()->as<TetherStateSpace>();
  const auto& mv = setup->getSpaceInformation()->getMotionValidator();
  ob::ScopedState<> a(setup->getStateSpace()), b(setup->getStateSpace()), c(setup->getStateSpace());
  space->Set(a.get(), model::ToTether({-2.0, 1.5, 3.0}).state);
  space->Set(b.get(), model::ToTether({2.0, 1.5, 3.0}).state);
  space->Set(c.get(), model::ToTether({-2.0, 1.5, 0.5}).state);
  EXPECT_FALSE(mv->checkMotion(a.get(), b.get()));
  EXPECT_TRUE(mv->checkMotion(a.get(), c.get()));
  std::pair<ob::State*, double> last(nullptr, -1.0);
  EXPECT_FALSE(mv->checkMotion(a.get(), b.get(), last));
  EXPECT_GT(last.second, 0.2);
  EXPECT_LT(last.second, 0.5);
}

}  // namespace
}  // namespace tetherplan::planner::internal
