#include "tetherplan/control/rate_limits.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tetherplan::control {

RateLimits RateLimits::FromPlant(const model::PlantParams& plant) {
  // The dynamic plant has no elevation stop: its flight controller can fly over the reel.
  const double stop = plant.model == model::PlantModel::kDynamic ? 90.0 : plant.max_elevation_deg;
  return {plant.max_length_rate_mps, plant.max_elevation_rate_radps, plant.max_azimuth_rate_radps, stop};
}

std::string RateLimits::Validate() const {
  const std::pair<const char*, double> fields[] = {{"max_length_rate_mps", max_length_rate_mps},
                                                   {"max_elevation_rate_radps", max_elevation_rate_radps},
                                                   {"max_azimuth_rate_radps", max_azimuth_rate_radps}};
  for (const auto& [name, v] : fields) {
    if (!(std::isfinite(v) && v > 0.0)) {
      std::ostringstream os;
      os << "rate limit " << name << " = " << v << " must be finite and > 0";
      return os.str();
    }
  }
  if (!(std::isfinite(max_elevation_deg) && max_elevation_deg > -90.0 && max_elevation_deg <= 90.0)) {
    std::ostringstream os;
    os << "max_elevation_deg = " << max_elevation_deg << " must be within (-90, 90]";
    return os.str();
  }
  return {};
}

namespace {
inline double Finite(double v) { return std::isfinite(v) ? v : 0.0; }
}  // namespace

TetherState RateLimits::ClampEachAxis(const TetherState& u) const {
  return {std::clamp(Finite(u.length), -max_length_rate_mps, max_length_rate_mps),
          std::clamp(Finite(u.elevation), -max_elevation_rate_radps, max_elevation_rate_radps),
          std::clamp(Finite(u.azimuth), -max_azimuth_rate_radps, max_azimuth_rate_radps)};
}

TetherState RateLimits::ScaleUniformly(const TetherState& u) const {
  if (!(std::isfinite(u.length) && std::isfinite(u.elevation) && std::isfinite(u.azimuth))) return {};
  const double ratio =
      std::max({1.0, std::abs(u.length) / max_length_rate_mps, std::abs(u.elevation) / max_elevation_rate_radps,
                std::abs(u.azimuth) / max_azimuth_rate_radps});
  // Clamp as well: the division can leave a component one ulp over its limit.
  return ClampEachAxis({u.length / ratio, u.elevation / ratio, u.azimuth / ratio});
}

bool RateLimits::Contains(const TetherState& u, double tol) const {
  return std::isfinite(u.length) && std::isfinite(u.elevation) && std::isfinite(u.azimuth) &&
         std::abs(u.length) <= max_length_rate_mps + tol && std::abs(u.elevation) <= max_elevation_rate_radps + tol &&
         std::abs(u.azimuth) <= max_azimuth_rate_radps + tol;
}

}  // namespace tetherplan::control
