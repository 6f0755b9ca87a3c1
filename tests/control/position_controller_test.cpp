#include "tetherplan/control/position_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"

namespace tetherplan::control {
namespace {

using model::kDegToRad;
using model::kPi;

TEST(PositionController, Eq3To5TermByTermOnAHandComputedCase) {
  PositionGains g;
  g.kp = {1.0, 2.0, 3.0};
  g.kd = {0.5, 0.25, 0.1};
  g.derivative_filter_time_constant_s = 0.1;
  PositionController pd(g);
  const TetherState desired{3.0, 0.6, 0.2};
  // First step: no history, pure P term: u = K_P e with e = (1, 0.2, 0.1).
  const TetherState u0 = pd.Step(desired, {2.0, 0.4, 0.1}, 0.02);
  EXPECT_NEAR(u0.length, 1.0, 1e-12);
  EXPECT_NEAR(u0.elevation, 0.4, 1e-12);
  EXPECT_NEAR(u0.azimuth, 0.3, 1e-12);
  // Second step: e = (0.9, 0.15, 0.1); raw e-dot = (-5, -2.5, 0); filtered by (1 - exp(-0.2)).
  const double a = 1.0 - std::exp(-0.02 / 0.1);
  const TetherState u1 = pd.Step(desired, {2.1, 0.45, 0.1}, 0.02);
  EXPECT_NEAR(u1.length, 0.9 + 0.5 * a * -5.0, 1e-12);
  EXPECT_NEAR(u1.elevation, 2.0 * 0.15 + 0.25 * a * -2.5, 1e-12);
  EXPECT_NEAR(u1.azimuth, 0.3, 1e-12);
}

TEST(PositionController, AzimuthErrorTakesTheShortWayAcrossPi) {
  // From 170 deg to -170 deg is +20 deg, not -340 deg.
  const TetherState e =
      PositionController::TrackingError({2.0, 0.3, -170.0 * kDegToRad}, {2.0, 0.3, 170.0 * kDegToRad});
  EXPECT_NEAR(e.azimuth, 20.0 * kDegToRad, 1e-12);
  const TetherState e2 =
      PositionController::TrackingError({2.0, 0.3, 170.0 * kDegToRad}, {2.0, 0.3, -170.0 * kDegToRad});
  EXPECT_NEAR(e2.azimuth, -20.0 * kDegToRad, 1e-12);
}

TEST(PositionController, FilteredDerivativeBoundsNoiseAmplification) {
  // White noise of std s on the sensed length: an unfiltered K_D e-dot at 50 Hz would have std
  // K_D * s * sqrt(2) / dt = 0.15 * 0.01 * 1.41 * 50 = 0.106; the filter cuts it well below that.
  PositionController pd;
  model::Rng rng(5);
  double sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const TetherState u = pd.Step({2.0, 0.3, 0.0}, {2.0 + 0.01 * rng.StandardNormal(), 0.3, 0.0}, 0.02);
    const double d = u.length - 1.2 * (2.0 - 2.0);  // P part is ~0 on average
    sum2 += d * d;
  }
  EXPECT_LT(std::sqrt(sum2 / n), 0.05);
}

TEST(PositionController, NonFiniteInputGivesZeroAndKeepsHistory) {
  PositionController pd;
  const TetherState u = pd.Step({2.0, 0.3, 0.0}, {std::nan(""), 0.3, 0.0}, 0.02);
  EXPECT_EQ(u.length, 0.0);
  EXPECT_EQ(u.elevation, 0.0);
  EXPECT_EQ(pd.Step({2.0, 0.3, 0.0}, {2.0, 0.3, 0.0}, 0.0).length, 0.0);
}

TEST(PositionGains, DefaultsValidAndNegativeGainRejected) {
  EXPECT_EQ(PositionGains{}.Validate(), "");
  PositionGains g;
  g.kd.azimuth = -0.1;
  EXPECT_NE(g.Validate().find("kd.azimuth = -0.1"), std::string::npos);
  EXPECT_THROW(PositionController{g}, Error);
}

}  // namespace
}  // namespace tetherplan::control
