#include "tetherplan/control/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tetherplan::control {
namespace {

using model::kPi;
using model::Polyline;
using model::Vec3;

TEST(Metrics, StraightOffsetLineHasConstantCrossTrackError) {
  const Polyline reference{{0, 1, 0}, {3, 1, 0}};
  const Polyline flown{{0, 1.2, 0}, {3, 1.2, 0}};
  const CrossTrackError e = ComputeCrossTrackError(flown, reference);
  EXPECT_NEAR(e.mean_m, 0.2, 1e-12);
  EXPECT_NEAR(e.max_m, 0.2, 1e-12);
  EXPECT_NEAR(ComputeAngularDifferenceDeg(flown), 0.0, 1e-9);
}

TEST(Metrics, RightAngleTurnGivesOneNinetyDegreeChordPair) {
  // 1 m east then 1 m north: resampled every 0.1 m, 20 chords; one pair turns 90 deg, the
  // other 18 pairs are straight: mean 90 / 19 deg.
  const Polyline turn{{0, 1, 0}, {1, 1, 0}, {1, 1, 1}};
  EXPECT_NEAR(ComputeAngularDifferenceDeg(turn), 90.0 / 19.0, 1e-6);
  EXPECT_NEAR(ComputeCrossTrackError(turn, turn).max_m, 0.0, 1e-12);
}

TEST(Metrics, CircleAngularDifferenceIsStepOverRadius) {
  // A circle of radius R sampled finely: chords of 0.1 m turn by ~0.1 / R rad each.
  const double R = 1.0;
  Polyline circle;
  for (int i = 0; i <= 3600; ++i) {
    const double a = 2.0 * kPi * i / 3600.0;
    circle.push_back({R * std::cos(a), 1.0, R * std::sin(a)});
  }
  EXPECT_NEAR(ComputeAngularDifferenceDeg(circle), 0.1 / R * 180.0 / kPi, 0.01);
  // Against its own centre point as reference, the cross-track error is R everywhere.
  const CrossTrackError e = ComputeCrossTrackError(circle, Polyline{{0, 1, 0}});
  EXPECT_NEAR(e.mean_m, R, 1e-6);
}

TEST(Metrics, DegenerateTrajectoriesAreFinite) {
  EXPECT_EQ(ComputeAngularDifferenceDeg({}), 0.0);
  EXPECT_EQ(ComputeAngularDifferenceDeg({{1, 1, 1}, {1, 1, 1}}), 0.0);
  const CrossTrackError e = ComputeCrossTrackError({{0, 1, 0}}, Polyline{{0, 0, 0}, {1, 0, 0}});
  EXPECT_NEAR(e.mean_m, 1.0, 1e-15);
}

TEST(Metrics, ObjectiveAndAggregate) {
  FlightRecord r;
  r.status = TrialStatus::kCompleted;
  r.time_s = 10.0;
  for (int i = 0; i <= 30; ++i) {
    FlightSample s;
    s.position = {0.1 * i, 1.1, 0.0};
    r.samples.push_back(s);
  }
  const TrialMetrics m = EvaluateTrial(0, r, Polyline{{0, 1, 0}, {3, 1, 0}}, 0.01);
  EXPECT_NEAR(m.cross_track_error_mean_m, 0.1, 1e-9);
  EXPECT_NEAR(m.objective, 0.1 + 0.01 * m.angular_difference_mean_deg, 1e-12);
  TrialMetrics other = m;
  other.completed = false;
  other.cross_track_error_mean_m = 0.3;
  const AggregateMetrics a = Aggregate({m, other});
  EXPECT_NEAR(a.completion_rate, 0.5, 1e-15);
  EXPECT_NEAR(a.cross_track_error_mean_m, 0.2, 1e-12);
}

}  // namespace
}  // namespace tetherplan::control
