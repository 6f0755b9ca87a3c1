#include "tetherplan/control/velocity_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tetherplan::control {

const char* ToString(VelocityForm f) { return f == VelocityForm::kPaper ? "paper" : "damped_least_squares"; }

std::string VelocityOptions::Validate() const {
  std::ostringstream os;
  if (!(std::isfinite(dls_threshold_m) && dls_threshold_m > 0.0))
    os << "dls_threshold_m = " << dls_threshold_m << " must be finite and > 0";
  else if (!(std::isfinite(dls_max_damping_m) && dls_max_damping_m > 0.0))
    os << "dls_max_damping_m = " << dls_max_damping_m << " must be finite and > 0";
  return os.str();
}

VelocityCommand ComputeVelocityCommand(const TetherState& sensed, const Vec3& target, double speed_mps,
                                       const VelocityOptions& options) {
  return ComputeVelocityCommand(sensed, model::Basis(sensed), target, speed_mps, options);
}

VelocityCommand ComputeVelocityCommand(const TetherState& sensed, const model::TetherBasis& b, const Vec3& target,
                                       double speed_mps, const VelocityOptions& options) {
  VelocityCommand out;
  // J = [e_L, e_theta, e_phi] diag(1, L, L cos(theta)) with an orthonormal basis, so its SVD is
  // at hand from one evaluation of the basis: U = the basis, singular values s = (1, L, L cos).
  const Vec3 p_s = sensed.length * b.radial;  // Eq. 1 without recomputing the trigonometry
  const Vec3 to_target = target - p_s;
  const double distance = to_target.norm();
  if (!(std::isfinite(distance) && std::isfinite(speed_mps)) || distance < 1e-9) {
    out.rates = TetherState{};
    out.cartesian_velocity = Vec3::Zero();
    out.degraded = !std::isfinite(distance);
    return out;
  }
  // Eq. 8: x-dot = alpha (p_d - p_s) / ||p_d - p_s||.
  out.cartesian_velocity = speed_mps * to_target / distance;

  const double s[3] = {1.0, sensed.length, sensed.length * b.elevation.y()};  // e_theta.y = cos
  const double projected[3] = {b.radial.dot(out.cartesian_velocity), b.elevation.dot(out.cartesian_velocity),
                               b.azimuth.dot(out.cartesian_velocity)};
  double u[3];
  if (options.form == VelocityForm::kPaper) {
    // Eq. 10: u = J^-1 x-dot, J^-1 = diag(1, 1/L, 1/(L cos)) U^T in closed form (model/).
    const model::JacobianInverse inv = model::InverseJacobian(sensed, b);
    const Vec3 rates = inv.matrix * out.cartesian_velocity;
    u[0] = rates.x();
    u[1] = rates.y();
    u[2] = rates.z();
    out.degraded = inv.status == model::JacobianStatus::kSingular;
  } else {
    // u = V diag(s / (s^2 + lambda^2)) U^T x-dot with lambda^2 = lambda_max^2 (1 - (s_min/eps)^2)
    // below the threshold eps.
    const double s_min = std::min({std::abs(s[0]), std::abs(s[1]), std::abs(s[2])});
    double lambda2 = 0.0;
    if (s_min < options.dls_threshold_m) {
      const double ratio = s_min / options.dls_threshold_m;
      lambda2 = options.dls_max_damping_m * options.dls_max_damping_m * (1.0 - ratio * ratio);
      out.degraded = true;
    }
    for (int i = 0; i < 3; ++i) {
      const double denom = s[i] * s[i] + lambda2;
      u[i] = denom > 0.0 ? s[i] / denom * projected[i] : 0.0;
    }
  }
  out.rates = TetherState{u[0], u[1], u[2]};
  return out;
}

}  // namespace tetherplan::control
