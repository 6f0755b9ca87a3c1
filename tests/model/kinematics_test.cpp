#include "tetherplan/model/kinematics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tetherplan/model/random.hpp"

namespace tetherplan::model {
namespace {

constexpr std::uint64_t kSeed = 20261214;

TetherState RandomState(Rng& rng, double max_elevation = 0.5 * kPi - 1e-3) {
  return {0.01 + 45.0 * rng.Uniform01(), -max_elevation + 2.0 * max_elevation * rng.Uniform01(),
          WrapAngle(-kPi + 2.0 * kPi * rng.Uniform01())};
}

TEST(WrapAngle, LandsInHalfOpenIntervalAndIsIdempotent) {
  // The full circle in 1 degree steps, several turns each way (ArduPilot's sweep).
  for (int deg = -1080; deg <= 1080; ++deg) {
    const double a = deg * kDegToRad;
    const double w = WrapAngle(a);
    ASSERT_GT(w, -kPi) << deg;
    ASSERT_LE(w, kPi) << deg;
    ASSERT_EQ(WrapAngle(w), w) << deg;
    ASSERT_NEAR(std::remainder(a - w, 2.0 * kPi), 0.0, 1e-12) << deg;
  }
}

TEST(WrapAngle, PlusMinusPiMapToPlusPi) {
  EXPECT_EQ(WrapAngle(kPi), kPi);
  EXPECT_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi + 1e-9), -kPi + 1e-9, 1e-15);
  EXPECT_TRUE(std::isnan(WrapAngle(std::nan(""))));
}

TEST(Kinematics, Eq1MatchesHandComputedCase) {
  // L = 2, theta = 30 deg, phi = 60 deg: x = 2 cos30 sin60 = 1.5, y = 1, z = 2 cos30 cos60.
  const Vec3 p = ToCartesian({2.0, 30.0 * kDegToRad, 60.0 * kDegToRad});
  EXPECT_NEAR(p.x(), 1.5, 1e-12);
  EXPECT_NEAR(p.y(), 1.0, 1e-12);
  EXPECT_NEAR(p.z(), std::sqrt(3.0) / 2.0, 1e-12);
}

TEST(Kinematics, RoundTripsOverSeededRandomStates) {
  Rng rng(kSeed);
  for (int i = 0; i < 100000; ++i) {
    const TetherState q = RandomState(rng);
    const TetherConversion back = ToTether(ToCartesian(q));
    ASSERT_TRUE(back.azimuth_defined);
    // Cartesian -> tether -> Cartesian within 1e-9 L.
    const Vec3 p = ToCartesian(q);
    ASSERT_LE((ToCartesian(back.state) - p).norm(), 1e-9 * q.length) << "seed " << kSeed << " i " << i;
    ASSERT_NEAR(back.state.length, q.length, 1e-9 * q.length);
    ASSERT_NEAR(back.state.elevation, q.elevation, 1e-9);
  }
}

TEST(Kinematics, PolesAndOriginAreDefinedAndFlagged) {
  const TetherConversion up = ToTether(Vec3(0.0, 2.0, 0.0));
  EXPECT_FALSE(up.azimuth_defined);
  EXPECT_EQ(up.state.azimuth, 0.0);
  EXPECT_DOUBLE_EQ(up.state.elevation, 0.5 * kPi);
  EXPECT_DOUBLE_EQ(up.state.length, 2.0);
  const TetherConversion origin = ToTether(Vec3::Zero());
  EXPECT_FALSE(origin.azimuth_defined);
  EXPECT_EQ(origin.state.length, 0.0);
  EXPECT_EQ(origin.state.elevation, 0.0);
  // Just off the pole, atan2 keeps full accuracy where asin(y/L) would lose it.
  const TetherConversion near = ToTether(Vec3(1e-12, 1.0, 0.0));
  EXPECT_TRUE(near.azimuth_defined);
  EXPECT_NEAR(near.state.elevation, 0.5 * kPi - 1e-12, 1e-15);
}

TEST(Jacobian, MatchesCentralFiniteDifferences) {
  Rng rng(kSeed + 1);
  for (int i = 0; i < 2000; ++i) {
    const TetherState q = RandomState(rng);
    const Mat3 j = Jacobian(q);
    const double h = 1e-6;
    for (int c = 0; c < 3; ++c) {
      TetherState plus = q, minus = q;
      double* pp = c == 0 ? &plus.length : c == 1 ? &plus.elevation : &plus.azimuth;
      double* pm = c == 0 ? &minus.length : c == 1 ? &minus.elevation : &minus.azimuth;
      *pp += h;
      *pm -= h;
      const Vec3 fd = (ToCartesian(plus) - ToCartesian(minus)) / (2.0 * h);
      ASSERT_LE((fd - j.col(c)).norm(), 1e-6 * std::max(1.0, q.length)) << "i " << i << " column " << c;
    }
  }
}

TEST(Jacobian, Eq6TermByTerm) {
  const TetherState q{2.0, 30.0 * kDegToRad, 60.0 * kDegToRad};
  const double ct = std::cos(q.elevation), st = std::sin(q.elevation);
  const double cp = std::cos(q.azimuth), sp = std::sin(q.azimuth), L = q.length;
  Mat3 expected;
  expected << ct * sp, -L * st * sp, L * ct * cp,  //
      st, L * ct, 0.0,                             //
      ct * cp, -L * st * cp, -L * ct * sp;
  EXPECT_LE((Jacobian(q) - expected).norm(), 1e-14);
}

// The angle-free forms the dynamic plant's flight controller and localiser use at 100 Hz.
TEST(Jacobian, AtACartesianPointItIsEq6AtThatPointsTetherState) {
  Rng rng(kSeed + 4);
  for (int i = 0; i < 100000; ++i) {
    const TetherState q = RandomState(rng, 0.5 * kPi - 1e-9);
    const Mat3 j = JacobianAt(ToCartesian(q));
    ASSERT_LE((j - Jacobian(q)).norm(), 1e-12 * std::max(1.0, q.length)) << "seed " << kSeed + 4 << " i " << i;
  }
  // Above the reel the azimuth is ToTether's 0; at the origin the radial direction is q = 0's.
  const Mat3 up = JacobianAt(Vec3(0.0, 2.0, 0.0));
  EXPECT_LE((up - Jacobian(ToTether(Vec3(0.0, 2.0, 0.0)).state)).norm(), 1e-15);
  EXPECT_TRUE(up.allFinite());
  const Mat3 origin = JacobianAt(Vec3::Zero());
  EXPECT_EQ(Vec3(origin.col(0)), Vec3::UnitZ());
  EXPECT_EQ(Vec3(origin.col(1)), Vec3::Zero());
  EXPECT_EQ(Vec3(origin.col(2)), Vec3::Zero());
}

TEST(Basis, RaisedIsTheBasisOfTheElevationWhoseTangentIsRaised) {
  Rng rng(kSeed + 5);
  auto near = [](const TetherBasis& a, const TetherBasis& b, double tol) {
    return (a.radial - b.radial).norm() <= tol && (a.elevation - b.elevation).norm() <= tol &&
           (a.azimuth - b.azimuth).norm() <= tol;
  };
  for (int i = 0; i < 100000; ++i) {
    const TetherState q = RandomState(rng);
    const double rise = -3.0 + 6.0 * rng.Uniform01();
    const TetherState raised{q.length, std::atan(std::tan(q.elevation) + rise), q.azimuth};
    ASSERT_TRUE(near(BasisRaised(ToCartesian(q), rise), Basis(raised), 1e-12)) << "seed " << kSeed + 5 << " i " << i;
    ASSERT_TRUE(near(BasisRaised(ToCartesian(q), 0.0), Basis(q), 1e-12)) << i;
  }
  // A vanishing tension's slope: the tangent hangs straight down from the airframe (90 deg), finite.
  const TetherBasis hanging = BasisRaised(Vec3(3.0, 1.0, 4.0), 1e11);
  EXPECT_TRUE(near(hanging, Basis(TetherState{1.0, 0.5 * kPi, std::atan2(3.0, 4.0)}), 1e-10));
  // Above the reel and at the origin: ToTether's states there.
  EXPECT_TRUE(near(BasisRaised(Vec3(0.0, 2.0, 0.0), 0.7), Basis(TetherState{2.0, 0.5 * kPi, 0.0}), 1e-15));
  EXPECT_TRUE(near(BasisRaised(Vec3::Zero(), 0.7), Basis(TetherState{}), 0.0));
}

TEST(Jacobian, InverseTimesJacobianIsIdentityAwayFromSingularities) {
  Rng rng(kSeed + 2);
  for (int i = 0; i < 10000; ++i) {
    TetherState q = RandomState(rng, 85.0 * kDegToRad);
    q.length += 0.1;
    const JacobianInverse inv = InverseJacobian(q);
    ASSERT_EQ(inv.status, JacobianStatus::kRegular);
    ASSERT_LE((Jacobian(q) * inv.matrix - Mat3::Identity()).norm(), 1e-10) << i;
    ASSERT_NEAR(inv.abs_determinant, std::abs(Jacobian(q).determinant()), 1e-9 * inv.abs_determinant + 1e-12);
    ASSERT_NEAR(inv.abs_determinant, q.length * q.length * std::cos(q.elevation), 1e-9 * q.length * q.length);
  }
}

TEST(Jacobian, SingularAtTheApexAndAtZeroLengthIsFiniteAndFlagged) {
  for (const TetherState q : {TetherState{2.0, 0.5 * kPi, 0.3}, TetherState{0.0, 0.2, 0.1},
                              TetherState{2.0, -0.5 * kPi, 0.0}, TetherState{0.0, 0.5 * kPi, 0.0}}) {
    const JacobianInverse inv = InverseJacobian(q);
    EXPECT_EQ(inv.status, JacobianStatus::kSingular);
    EXPECT_TRUE(inv.matrix.allFinite());
    EXPECT_TRUE(std::isfinite(ConditionNumber(q)));
    EXPECT_EQ(ConditionNumber(q), kMaxConditionNumber);
  }
}

TEST(Jacobian, ConditionNumberMatchesSingularValues) {
  Rng rng(kSeed + 3);
  for (int i = 0; i < 500; ++i) {
    TetherState q = RandomState(rng, 80.0 * kDegToRad);
    q.length += 0.1;
    Eigen::JacobiSVD<Mat3> svd(Jacobian(q));
    const auto s = svd.singularValues();
    ASSERT_NEAR(ConditionNumber(q), s(0) / s(2), 1e-8 * s(0) / s(2));
  }
}

TEST(SingularCone, MembershipAndSignedDistanceAtTheEdge) {
  const SingularCone cone{10.0 * kDegToRad};
  const double edge = cone.EdgeElevation();
  const Vec3 inside = ToCartesian({2.0, edge + 1e-6, 0.4});
  const Vec3 outside = ToCartesian({2.0, edge - 1e-6, 0.4});
  EXPECT_TRUE(cone.Contains(inside));
  EXPECT_FALSE(cone.Contains(outside));
  EXPECT_LT(cone.SignedDistance(inside), 0.0);
  EXPECT_GT(cone.SignedDistance(outside), 0.0);
  EXPECT_TRUE(cone.Contains(Vec3(0.0, 1.0, 0.0)));
  // On the vertical axis at height h, the distance to a 10 deg cone is h sin(10 deg).
  EXPECT_NEAR(cone.SignedDistance(Vec3(0.0, 2.0, 0.0)), -2.0 * std::sin(10.0 * kDegToRad), 1e-12);
  // A horizontal point at distance r: r sin(80 deg).
  EXPECT_NEAR(cone.SignedDistance(Vec3(3.0, 0.0, 0.0)), 3.0 * std::sin(80.0 * kDegToRad), 1e-12);
  // Below the reel, the apex is the nearest point.
  EXPECT_NEAR(cone.SignedDistance(Vec3(0.0, -2.0, 0.0)), 2.0, 1e-12);
  EXPECT_EQ(cone.SignedDistance(Vec3::Zero()), 0.0);
}

TEST(Rng, SameSeedSameStreamAndNormalMoments) {
  Rng a(7), b(7), c(8);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
  EXPECT_NE(Rng(7).NextU64(), c.NextU64());
  Rng n(kSeed);
  double sum = 0, sum2 = 0;
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    const double x = n.StandardNormal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / count, 0.0, 0.01);
  EXPECT_NEAR(sum2 / count, 1.0, 0.01);
}

// The ziggurat against the normal distribution itself: Kolmogorov-Smirnov over 10^6 draws, the
// third and fourth moments, the tail beyond R (the base layer's own path) and the wedges, and both
// signs; its tables close (the top layer's edge meets f = 1, every layer has the same area).
TEST(Rng, ZigguratDrawsTheNormalDistribution) {
  const ZigguratTables& z = Ziggurat();
  const double area = z.x[1] * (z.f[2] - z.f[1]);
  for (int i = 1; i < 127; ++i) EXPECT_NEAR(z.x[i] * (z.f[i + 1] - z.f[i]), area, 1e-12) << "layer " << i;
  EXPECT_NEAR(z.f[127] + area / z.x[127], 1.0, 1e-9);
  EXPECT_EQ(z.x[128], 0.0);
  Rng n(11);
  const int count = 1000000;
  std::vector<double> x(count);
  double m3 = 0.0, m4 = 0.0;
  int tail = 0, negative = 0;
  for (double& v : x) {
    v = n.StandardNormal();
    ASSERT_TRUE(std::isfinite(v));
    m3 += v * v * v;
    m4 += v * v * v * v;
    tail += std::abs(v) > z.x[1] ? 1 : 0;
    negative += v < 0.0 ? 1 : 0;
  }
  EXPECT_NEAR(m3 / count, 0.0, 0.02);
  EXPECT_NEAR(m4 / count, 3.0, 0.05);
  // P(|X| > 3.4426) = 5.76e-4: 576 expected, sd 24.
  EXPECT_NEAR(tail, 576, 100);
  EXPECT_NEAR(negative, count / 2, 2500);
  std::sort(x.begin(), x.end());
  double d = 0.0;
  for (int i = 0; i < count; ++i) {
    const double cdf = 0.5 * std::erfc(-x[i] / std::sqrt(2.0));
    d = std::max({d, std::abs(cdf - static_cast<double>(i) / count), std::abs(cdf - static_cast<double>(i + 1) / count)});
  }
  // The KS statistic's 99.9 % critical value for n = 10^6 is 1.95 / sqrt(n).
  EXPECT_LT(d, 1.95e-3);
}

}  // namespace
}  // namespace tetherplan::model

namespace tetherplan::model {
namespace {

// ConeMembership answers exactly what SingularCone::Contains answers: over random points, points
// within an ulp-scale band of the edge, the apex, the horizon and every half angle in [0, 90).
TEST(ConeMembership, AgreesWithContainsEverywhere) {
  Rng rng(17);
  long checked = 0, inside = 0;
  for (double half_deg : {0.0, 1e-9, 0.5, 5.0, 10.0, 12.0, 30.0, 60.0, 89.0, 89.999999}) {
    const SingularCone cone{half_deg * kDegToRad};
    const ConeMembership fast(cone);
    auto check = [&](const Vec3& p) {
      ASSERT_EQ(fast.Contains(p), cone.Contains(p)) << half_deg << " deg at " << p.transpose();
      ++checked;
      inside += cone.Contains(p) ? 1 : 0;
    };
    for (int k = 0; k < 20000; ++k) {
      const Vec3 p(-10.0 + 20.0 * rng.Uniform01(), -2.0 + 12.0 * rng.Uniform01(), -10.0 + 20.0 * rng.Uniform01());
      check(p);
      // The same direction moved onto the edge, then a hair either side of it.
      const double h = std::hypot(p.x(), p.z());
      const double e = cone.EdgeElevation();
      for (double d : {-1e-12, -1e-15, 0.0, 1e-15, 1e-12}) {
        const double el = e + d;
        check(Vec3(p.x(), h * std::tan(el), p.z()));
      }
    }
    check(Vec3(0.0, 2.0, 0.0));
    check(Vec3(0.0, 0.0, 0.0));
    check(Vec3(1.0, 0.0, 0.0));
    check(Vec3(1.0, -0.0, 0.0));
    check(Vec3(std::nan(""), 1.0, 0.0));
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(checked, 1000000);
}

}  // namespace
}  // namespace tetherplan::model
