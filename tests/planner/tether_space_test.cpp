// The OMPL adapters: the state space passes OMPL's own sanity checks, and the checkers implement
// the contract's scene rules.
#include <gtest/gtest.h>

#include "ompl_tether_space.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/detour.hpp"

#include <cstring>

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

// The position kept beside a state is never stale: over seeded random states written every way
// OMPL writes them (Set, its components directly, copyState, the sampler, enforceBounds), it is
// ToCartesian's of the state's current coordinates, bit for bit, -0 azimuth included.
TEST(TetherStateSpace, ThePositionKeptWithAStateFollowsEveryChangeToIt) {
  Scene scene;
  auto space = std::make_shared<TetherStateSpace>(scene);
  space->setup();
  ob::StateSamplerPtr sampler = space->allocStateSampler();
  ob::ScopedState<> a(space), b(space);
  model::Rng rng(5);
  auto same = [](const Vec3& x, const Vec3& y) { return std::memcmp(x.data(), y.data(), sizeof(double) * 3) == 0; };
  auto check = [&](const ob::State* s, int k) {
    EXPECT_TRUE(same(TetherStateSpace::Position(s), model::ToCartesian(TetherStateSpace::Get(s)))) << k;
  };
  for (int k = 0; k < 500; ++k) {
    const model::TetherState q{1.0 + 20.0 * rng.Uniform01(), 1.3 * rng.Uniform01(), 6.0 * rng.Uniform01() - 3.0};
    space->Set(a.get(), q);
    check(a.get(), k);
    auto* c = a->as<ob::CompoundState>();
    c->as<ob::RealVectorStateSpace::StateType>(0)->values[k % 2] *= 0.9;  // a component written directly
    check(a.get(), k);
    c->as<ob::SO2StateSpace::StateType>(1)->value = k % 3 == 0 ? -0.0 : 4.0 * rng.Uniform01();
    check(a.get(), k);
    space->enforceBounds(a.get());
    check(a.get(), k);
    space->copyState(b.get(), a.get());
    check(b.get(), k);
    sampler->sampleUniform(b.get());
    check(b.get(), k);
    EXPECT_NEAR(
        space->distance(a.get(), b.get()),
        (model::ToCartesian(TetherStateSpace::Get(a.get())) - model::ToCartesian(TetherStateSpace::Get(b.get())))
            .norm(),
        0.0);
  }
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
