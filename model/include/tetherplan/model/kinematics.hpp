// Tether kinematics of the paper (Xiao, Dufek, Murphy, "Benchmarking Tether-based UAV Motion
// Primitives"): tether coordinates <-> the reel frame (Eq. 1, 2), the Jacobian (Eq. 6) and its
// closed-form inverse, and the singular cone above the reel.
//
// Reel frame: origin at the tether's exit from the reel, x east, y up, z north.
// Tether coordinates: length L (m), elevation theta above the horizontal, azimuth phi from +z
// towards +x, wrapped to (-pi, pi].
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tetherplan::model {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

// The tether's configuration, or a rate of it (L-dot, theta-dot, phi-dot) for commands.
struct TetherState {
  double length = 0.0;     // m
  double elevation = 0.0;  // rad, above the horizontal
  double azimuth = 0.0;    // rad, from +z towards +x
};

// Wraps an angle to (-pi, pi]; idempotent; a non-finite angle is returned unchanged.  Inline: the
// plant wraps its azimuth every physics step, and it is almost always in range already.
double WrapAngleSlow(double angle_rad);
inline double WrapAngle(double angle_rad) {
  if (angle_rad > -kPi && angle_rad <= kPi) return angle_rad;
  return WrapAngleSlow(angle_rad);
}

// Eq. 1: x = L cos(theta) sin(phi), y = L sin(theta), z = L cos(theta) cos(phi).
Vec3 ToCartesian(const TetherState& q);

// Eq. 2, written as theta = atan2(y, hypot(x, z)) so it stays accurate at the poles.
struct TetherConversion {
  TetherState state;
  // False above or below the reel (x = z = 0) and at the origin, where the azimuth has no meaning;
  // the azimuth is then 0 (and the elevation 0 at the origin): defined, finite, flagged.
  bool azimuth_defined = true;
};
TetherConversion ToTether(const Vec3& p_reel);

// Eq. 6: x-dot = J(q) u with u = (L-dot, theta-dot, phi-dot).
// J = [e_L, L e_theta, L cos(theta) e_phi] with the orthonormal tether basis below, hence
// |det J| = L^2 |cos(theta)| and singular values 1, L, L |cos(theta)|.
Mat3 Jacobian(const TetherState& q);

// The orthonormal tether basis at q: radial (along the tether), elevation and azimuth directions.
struct TetherBasis {
  Vec3 radial, elevation, azimuth;
};
TetherBasis Basis(const TetherState& q);

// The sines and cosines of a state's two angles, and Eq. 1 and the basis from them: what
// ToCartesian and Basis compute, bit for bit, for a caller that reads one state several ways
// (the kinematic plant's log, slow processes and sensor at a shared instant).
struct TetherTrig {
  double st = 0.0, ct = 1.0, sp = 0.0, cp = 1.0;  // sin, cos of the elevation; of the azimuth
};
inline TetherTrig TrigOf(const TetherState& q) {
  return {std::sin(q.elevation), std::cos(q.elevation), std::sin(q.azimuth), std::cos(q.azimuth)};
}
inline Vec3 ToCartesian(double length, const TetherTrig& t) {
  return {length * t.ct * t.sp, length * t.st, length * t.ct * t.cp};
}
inline TetherBasis Basis(const TetherTrig& t) {
  return {Vec3(t.ct * t.sp, t.st, t.ct * t.cp), Vec3(-t.st * t.sp, t.ct, -t.st * t.cp), Vec3(t.cp, 0.0, -t.sp)};
}

// Eq. 6 at a Cartesian point p = ToCartesian(q), without an angle: with h = hypot(x, z) the
// columns are e_L = p / L, L e_theta = (-y x / h, h, -y z / h) and L cos(theta) e_phi = (z, 0, -x)
// (written h (x / h) and h (z / h)); above the reel the azimuth is ToTether's 0 (L e_theta =
// (0, 0, -y), the last column 0), at the origin e_L = (0, 0, 1) and the others 0.  For a caller at
// a high rate that starts from a position (the dynamic plant's flight controller): two square
// roots and a few divisions instead of ToTether's arctangents and Basis's sines and cosines.
Mat3 JacobianAt(const Vec3& p_reel);

// The basis of the direction of p with the tangent of its elevation raised by `tangent_rise` and
// its azimuth kept: Basis(q) for tan(q.elevation) = y / hypot(x, z) + tangent_rise, without an
// angle (the corrected tether direction of a catenary, whose tangent is steeper than its chord by
// a slope).  Above the reel the azimuth is 0; at the origin the basis of q = 0.
TetherBasis BasisRaised(const Vec3& p_reel, double tangent_rise);

enum class JacobianStatus {
  kRegular,   // the inverse is exact
  kSingular,  // L or cos(theta) below the guard: the inverse used the guarded value instead
};
const char* ToString(JacobianStatus status);

struct JacobianInverse {
  Mat3 matrix = Mat3::Identity();
  double abs_determinant = 0.0;  // of J itself, L^2 |cos(theta)|
  JacobianStatus status = JacobianStatus::kRegular;
};

// Closed form J^-1 = diag(1, 1/L, 1/(L cos(theta))) [e_L e_theta e_phi]^T.  Where L or
// L |cos(theta)| falls below `min_scale_m` the divisor is clamped to it (keeping its sign), so
// the result is always finite, and the status says kSingular.
JacobianInverse InverseJacobian(const TetherState& q, double min_scale_m = 1e-9);
// The same from the basis at q, for callers that already have it (the velocity controller).
JacobianInverse InverseJacobian(const TetherState& q, const TetherBasis& basis, double min_scale_m = 1e-9);

// 2-norm condition number of J, max(1, L, L|cos|) / min(1, L, L|cos|); capped at
// kMaxConditionNumber (a finite stand-in for infinity at the singularities).
inline constexpr double kMaxConditionNumber = 1e16;
double ConditionNumber(const TetherState& q);

// The cone of half-angle kappa around the vertical above the reel: points whose elevation
// exceeds 90 deg - kappa.  Velocity control (Eq. 10) is ill-conditioned inside it.
struct SingularCone {
  double half_angle_rad = 10.0 * kDegToRad;

  // True for points strictly above the cone's edge elevation (the apex itself included).
  bool Contains(const Vec3& p_reel) const;
  // Euclidean distance from p to the cone's surface, positive outside, negative inside.
  double SignedDistance(const Vec3& p_reel) const;
  // The elevation of the cone's edge, 90 deg - kappa.
  double EdgeElevation() const { return 0.5 * kPi - half_angle_rad; }
};

// SingularCone::Contains for many points (a flight's every sample): the same answer, with the
// trigonometry only near the edge.  Elevation > E is y / hypot(x, z) > tan E; where y^2 is below
// half or above twice tan^2 E (x^2 + z^2) the answer is certain whatever the rounding, and only in
// between is Contains itself asked.
class ConeMembership {
 public:
  explicit ConeMembership(const SingularCone& cone) : cone_(cone) {
    const double e = cone.EdgeElevation();
    exact_only_ = !(e > 0.0 && e < 0.5 * kPi);
    const double t = std::tan(e);
    tan2_ = t * t;
  }
  bool Contains(const Vec3& p) const {
    const double y = p.y();
    // Below the horizon, a NaN, or a cone the filter does not cover: as Contains says.
    if (exact_only_ || !(y > 0.0)) return cone_.Contains(p);
    const double y2 = y * y, h2 = p.x() * p.x() + p.z() * p.z();
    if (y2 < 0.5 * tan2_ * h2) return false;
    if (y2 > 2.0 * tan2_ * h2) return true;
    return cone_.Contains(p);
  }

 private:
  SingularCone cone_;
  double tan2_ = 0.0;
  bool exact_only_ = false;
};

}  // namespace tetherplan::model
