#include "tetherplan/control/velocity_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tetherplan/model/random.hpp"

namespace tetherplan::control {
namespace {

using model::kDegToRad;
using model::kPi;

TEST(VelocityController, Eq8To10ReproduceTheDesiredCartesianVelocity) {
  model::Rng rng(11);
  VelocityOptions paper;
  for (int i = 0; i < 5000; ++i) {
    const TetherState q{0.6 + 20.0 * rng.Uniform01(), (-60.0 + 140.0 * rng.Uniform01()) * kDegToRad,
                        model::WrapAngle(2.0 * kPi * rng.Uniform01())};
    const Vec3 target = model::ToCartesian(q) + Vec3(rng.StandardNormal(), rng.StandardNormal(), rng.StandardNormal());
    const VelocityCommand c = ComputeVelocityCommand(q, target, 0.3, paper);
    ASSERT_FALSE(c.degraded);
    // Eq. 8: speed alpha towards the target.
    ASSERT_NEAR(c.cartesian_velocity.norm(), 0.3, 1e-12);
    ASSERT_GT(c.cartesian_velocity.dot(target - model::ToCartesian(q)), 0.0);
    // Eq. 10 inverts Eq. 6: J u = x-dot.
    const Vec3 u(c.rates.length, c.rates.elevation, c.rates.azimuth);
    ASSERT_LE((model::Jacobian(q) * u - c.cartesian_velocity).norm(), 1e-10) << i;
  }
}

TEST(VelocityController, HandComputedCaseOnTheHorizon) {
  // At L = 2, theta = 0, phi = 0 the UAV is at (0, 0, 2); a target straight up at (0, 1, 2)
  // needs theta-dot = alpha / L and nothing else.
  const VelocityCommand c = ComputeVelocityCommand({2.0, 0.0, 0.0}, {0.0, 1.0, 2.0}, 0.4, VelocityOptions{});
  EXPECT_NEAR(c.rates.length, 0.0, 1e-15);
  EXPECT_NEAR(c.rates.elevation, 0.2, 1e-15);
  EXPECT_NEAR(c.rates.azimuth, 0.0, 1e-15);
  // Towards +x: phi-dot = alpha / (L cos(theta)).
  const VelocityCommand e = ComputeVelocityCommand({2.0, 0.0, 0.0}, {1.0, 0.0, 2.0}, 0.4, VelocityOptions{});
  EXPECT_NEAR(e.rates.azimuth, 0.2, 1e-15);
}

TEST(VelocityController, ApexIsFiniteAndDegradedInBothForms) {
  for (VelocityForm form : {VelocityForm::kPaper, VelocityForm::kDampedLeastSquares}) {
    VelocityOptions o;
    o.form = form;
    for (const TetherState q :
         {TetherState{1.5, 0.5 * kPi, 0.0}, TetherState{1.5, 0.5 * kPi - 1e-12, 2.0}, TetherState{0.0, 0.3, 0.0}}) {
      const VelocityCommand c = ComputeVelocityCommand(q, {1.0, 1.5, 0.0}, 0.3, o);
      EXPECT_TRUE(std::isfinite(c.rates.length) && std::isfinite(c.rates.elevation) && std::isfinite(c.rates.azimuth));
      EXPECT_TRUE(c.degraded) << ToString(form);
    }
  }
}

TEST(VelocityController, DampedFormBoundsTheAzimuthRateNearTheApex) {
  // The paper's form asks for alpha / (L cos(theta)) of azimuth rate: unbounded at the apex.
  // The damped form caps it near s / (s^2 + lambda^2) <= 1 / (2 lambda).
  VelocityOptions dls;
  dls.form = VelocityForm::kDampedLeastSquares;
  for (double el_deg : {89.0, 89.9, 89.999}) {
    const TetherState q{1.5, el_deg * kDegToRad, 0.0};
    const Vec3 target = model::ToCartesian(q) + Vec3(0.5, 0.0, 0.0);  // sideways: pure azimuth
    const VelocityCommand paper = ComputeVelocityCommand(q, target, 0.3, VelocityOptions{});
    const VelocityCommand damped = ComputeVelocityCommand(q, target, 0.3, dls);
    EXPECT_GT(std::abs(paper.rates.azimuth), 0.3 / (1.5 * std::cos(89.0 * kDegToRad)) * 0.99);
    EXPECT_LE(std::abs(damped.rates.azimuth), 0.3 / (2.0 * dls.dls_max_damping_m) + 1e-9);
  }
}

TEST(VelocityController, AtTheTargetItCommandsNothing) {
  const TetherState q{2.0, 0.3, 0.1};
  const VelocityCommand c = ComputeVelocityCommand(q, model::ToCartesian(q), 0.3, VelocityOptions{});
  EXPECT_EQ(c.rates.length, 0.0);
  EXPECT_EQ(c.cartesian_velocity.norm(), 0.0);
}

}  // namespace
}  // namespace tetherplan::control
