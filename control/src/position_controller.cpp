#include "tetherplan/control/position_controller.hpp"

#include <cmath>
#include <sstream>

#include "tetherplan/model/error.hpp"

namespace tetherplan::control {

std::string PositionGains::Validate() const {
  const std::pair<const char*, double> fields[] = {{"kp.length", kp.length},       {"kp.elevation", kp.elevation},
                                                   {"kp.azimuth", kp.azimuth},     {"kd.length", kd.length},
                                                   {"kd.elevation", kd.elevation}, {"kd.azimuth", kd.azimuth}};
  for (const auto& [name, v] : fields) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      std::ostringstream os;
      os << "position gain " << name << " = " << v << " must be finite and >= 0";
      return os.str();
    }
  }
  if (!(std::isfinite(derivative_filter_time_constant_s) && derivative_filter_time_constant_s > 0)) {
    std::ostringstream os;
    os << "derivative_filter_time_constant_s = " << derivative_filter_time_constant_s << " must be finite and > 0";
    return os.str();
  }
  return {};
}

PositionController::PositionController(const PositionGains& gains) : gains_(gains) {
  const std::string why = gains.Validate();
  if (!why.empty()) throw tetherplan::Error(ErrorKind::kMalformedInput, why);
}

void PositionController::Reset() {
  has_history_ = false;
  previous_error_ = TetherState{};
  filtered_rate_ = TetherState{};
}

TetherState PositionController::TrackingError(const TetherState& d, const TetherState& s) {
  // Eq. 3, with e_phi wrapped so the azimuth loop turns the short way.
  return {d.length - s.length, d.elevation - s.elevation, model::WrapAngle(d.azimuth - s.azimuth)};
}

TetherState PositionController::Step(const TetherState& desired, const TetherState& sensed, double dt_s) {
  const TetherState e = TrackingError(desired, sensed);
  if (!(std::isfinite(e.length) && std::isfinite(e.elevation) && std::isfinite(e.azimuth) && dt_s > 0.0)) return {};
  if (has_history_) {
    // e-dot through a first-order low-pass (discrete, exact for a held raw derivative).
    const double a = std::exp(-dt_s / gains_.derivative_filter_time_constant_s);
    auto filter = [&](double& f, double now, double before, bool wrap) {
      const double diff = wrap ? model::WrapAngle(now - before) : now - before;
      f = a * f + (1.0 - a) * diff / dt_s;
    };
    filter(filtered_rate_.length, e.length, previous_error_.length, false);
    filter(filtered_rate_.elevation, e.elevation, previous_error_.elevation, false);
    filter(filtered_rate_.azimuth, e.azimuth, previous_error_.azimuth, true);
  }
  previous_error_ = e;
  has_history_ = true;
  // Eq. 4: u = K_P e + K_D e-dot, each axis on its own.
  return {gains_.kp.length * e.length + gains_.kd.length * filtered_rate_.length,
          gains_.kp.elevation * e.elevation + gains_.kd.elevation * filtered_rate_.elevation,
          gains_.kp.azimuth * e.azimuth + gains_.kd.azimuth * filtered_rate_.azimuth};
}

}  // namespace tetherplan::control
