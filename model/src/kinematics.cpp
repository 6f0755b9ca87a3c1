#include "tetherplan/model/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace tetherplan::model {

double WrapAngleSlow(double a) {
  if (!std::isfinite(a)) return a;
  if (a > -kPi && a <= kPi) return a;
  double r = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

Vec3 ToCartesian(const TetherState& q) {
  // Eq. 1.
  return ToCartesian(q.length, TrigOf(q));
}

TetherConversion ToTether(const Vec3& p) {
  // Eq. 2, with theta = atan2(y, hypot(x, z)) instead of asin(y / L): exact at the poles and for
  // tiny L.  phi = atan2(x, z).
  TetherConversion out;
  const double horizontal = std::hypot(p.x(), p.z());
  out.state.length = p.norm();
  out.state.elevation = std::atan2(p.y(), horizontal);
  if (horizontal > 0.0) {
    out.state.azimuth = WrapAngle(std::atan2(p.x(), p.z()));
  } else {
    out.state.azimuth = 0.0;
    out.azimuth_defined = false;
  }
  return out;
}

TetherBasis Basis(const TetherState& q) { return Basis(TrigOf(q)); }

Mat3 Jacobian(const TetherState& q) {
  // Eq. 6, column by column: d/dL, d/dtheta, d/dphi of Eq. 1.
  const TetherBasis b = Basis(q);
  Mat3 j;
  j.col(0) = b.radial;
  j.col(1) = q.length * b.elevation;
  j.col(2) = q.length * std::cos(q.elevation) * b.azimuth;
  return j;
}

Mat3 JacobianAt(const Vec3& p) {
  const double length = p.norm();
  const double h = std::sqrt(p.x() * p.x() + p.z() * p.z());
  const double sp = h > 0.0 ? p.x() / h : 0.0, cp = h > 0.0 ? p.z() / h : 1.0;
  Mat3 j;
  j.col(0) = length > 0.0 ? Vec3(p / length) : Vec3::UnitZ();
  j.col(1) = Vec3(-p.y() * sp, h, -p.y() * cp);
  j.col(2) = Vec3(h * cp, 0.0, -h * sp);
  return j;
}

TetherBasis BasisRaised(const Vec3& p, double tangent_rise) {
  const double h = std::sqrt(p.x() * p.x() + p.z() * p.z());
  const double up = p.y() + tangent_rise * h, r = std::sqrt(up * up + h * h);
  TetherTrig t;
  if (r > 0.0) {
    t.st = up / r;
    t.ct = h / r;
  }
  if (h > 0.0) {
    t.sp = p.x() / h;
    t.cp = p.z() / h;
  }
  return Basis(t);
}

const char* ToString(JacobianStatus status) { return status == JacobianStatus::kRegular ? "regular" : "singular"; }

namespace {
double Guarded(double v, double min_abs, bool& clamped) {
  if (std::abs(v) >= min_abs) return v;
  clamped = true;
  return v < 0.0 ? -min_abs : min_abs;
}
}  // namespace

JacobianInverse InverseJacobian(const TetherState& q, double min_scale_m) {
  return InverseJacobian(q, Basis(q), min_scale_m);
}

JacobianInverse InverseJacobian(const TetherState& q, const TetherBasis& b, double min_scale_m) {
  const double c = b.elevation.y();  // e_theta = (-sin t sin p, cos t, -sin t cos p)
  bool clamped = false;
  const double s_theta = Guarded(q.length, min_scale_m, clamped);
  const double s_phi = Guarded(q.length * c, min_scale_m, clamped);
  JacobianInverse out;
  out.matrix.row(0) = b.radial.transpose();
  out.matrix.row(1) = b.elevation.transpose() / s_theta;
  out.matrix.row(2) = b.azimuth.transpose() / s_phi;
  out.abs_determinant = q.length * q.length * std::abs(c);
  out.status = clamped ? JacobianStatus::kSingular : JacobianStatus::kRegular;
  return out;
}

double ConditionNumber(const TetherState& q) {
  const double a = std::abs(q.length), b = std::abs(q.length * std::cos(q.elevation));
  const double hi = std::max({1.0, a, b}), lo = std::min({1.0, a, b});
  if (!(lo * kMaxConditionNumber > hi)) return kMaxConditionNumber;
  return hi / lo;
}

bool SingularCone::Contains(const Vec3& p) const { return ToTether(p).state.elevation > EdgeElevation(); }

double SingularCone::SignedDistance(const Vec3& p) const {
  const double r = p.norm();
  if (r == 0.0) return 0.0;  // the apex lies on the surface
  // Angle between p and the vertical axis, minus the cone's half-angle.
  const double from_vertical = 0.5 * kPi - ToTether(p).state.elevation;
  const double gap = from_vertical - half_angle_rad;
  if (gap >= 0.5 * kPi) return r;  // the apex is the nearest point of the surface
  return r * std::sin(gap);
}

}  // namespace tetherplan::model
