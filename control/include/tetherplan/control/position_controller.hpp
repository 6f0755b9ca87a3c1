// Position control, the paper's Eq. 3-5: three independent PD loops drive the tether length,
// elevation and azimuth to the waypoint's values (Eq. 2).  The azimuth error is wrapped so the
// UAV turns the short way; the derivative is taken on a low-pass filtered error so sensor noise
// is not amplified without bound.  The derivative acts on the error, as the paper writes it, so a
// waypoint switch kicks it (filtered): part of the dense-waypoint jitter the paper reports.
#pragma once

#include <string>

#include "tetherplan/model/kinematics.hpp"

namespace tetherplan::control {

using model::TetherState;

struct PositionGains {
  // Eq. 5: K_P = [K_PL, K_Ptheta, K_Pphi] (1/s), K_D = [K_DL, K_Dtheta, K_Dphi] (dimensionless).
  TetherState kp{1.2, 1.0, 1.0};
  TetherState kd{0.15, 0.15, 0.15};
  double derivative_filter_time_constant_s = 0.1;

  std::string Validate() const;
};

class PositionController {
 public:
  explicit PositionController(const PositionGains& gains = {});

  // Forgets the error history (the next step has no derivative term).
  void Reset();

  // u = K_P e + K_D e-dot, with e = q_d - q_s (Eq. 3, e_phi wrapped).  dt_s > 0.
  // Non-finite inputs give zero rates and leave the history untouched.  Unsaturated.
  TetherState Step(const TetherState& desired, const TetherState& sensed, double dt_s);

  // Eq. 3 with the azimuth error wrapped to (-pi, pi].
  static TetherState TrackingError(const TetherState& desired, const TetherState& sensed);

 private:
  PositionGains gains_;
  TetherState previous_error_;
  TetherState filtered_rate_;
  bool has_history_ = false;
};

}  // namespace tetherplan::control
