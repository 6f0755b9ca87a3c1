// Velocity control, the paper's Eq. 6-10: a constant-speed vector from the sensed position to
// the waypoint (Eq. 8), turned into tether rates by the inverse Jacobian (Eq. 10).  It is
// singular above the reel (theta = 90 deg); the damped least-squares form (as in KDL's
// ChainIkSolverVel_wdls) trades exactness for bounded rates there and says "degraded".
#pragma once

#include <string>

#include "tetherplan/model/kinematics.hpp"

namespace tetherplan::control {

using model::TetherState;
using model::Vec3;

enum class VelocityForm {
  kPaper,               // u = J^-1 x-dot exactly (guarded only against division by zero)
  kDampedLeastSquares,  // u = J^T (J J^T + lambda^2 I)^-1 x-dot, lambda > 0 near the singularity
};
const char* ToString(VelocityForm f);

struct VelocityOptions {
  VelocityForm form = VelocityForm::kPaper;
  // DLS: damping starts when the smallest singular value of J, min(1, L, L cos(theta)) — the
  // horizontal radius in metres at the apex — falls below this...
  double dls_threshold_m = 0.2;
  // ...and grows to this at the singularity (Nakamura's schedule).
  double dls_max_damping_m = 0.15;

  std::string Validate() const;
};

struct VelocityCommand {
  TetherState rates;        // unsaturated
  Vec3 cartesian_velocity;  // x-dot of Eq. 8
  bool degraded = false;    // singular (kPaper) or damped (kDampedLeastSquares)
};

// Eq. 8-10 at the sensed state.  `speed_mps` is alpha.  Within 1e-9 m of the target, zero.
VelocityCommand ComputeVelocityCommand(const TetherState& sensed, const Vec3& target, double speed_mps,
                                       const VelocityOptions& options);
// The same with the tether basis at `sensed` already evaluated (the executor has it).
VelocityCommand ComputeVelocityCommand(const TetherState& sensed, const model::TetherBasis& basis, const Vec3& target,
                                       double speed_mps, const VelocityOptions& options);

}  // namespace tetherplan::control
