// The command envelope: rates the executor may send to the plant, and the elevation it can reach.
#pragma once

#include <string>

#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/plant_params.hpp"

namespace tetherplan::control {

using model::TetherState;

struct RateLimits {
  // By default the default plant's limits (model::PlantParams).
  double max_length_rate_mps = model::PlantParams{}.max_length_rate_mps;
  double max_elevation_rate_radps = model::PlantParams{}.max_elevation_rate_radps;
  double max_azimuth_rate_radps = model::PlantParams{}.max_azimuth_rate_radps;
  // The plant's elevation stop (the stabiliser needs a horizontal tension component): a waypoint
  // above it, such as one exactly over the reel, is reached at its nearest reachable point.
  double max_elevation_deg = model::PlantParams{}.max_elevation_deg;

  static RateLimits FromPlant(const model::PlantParams& plant);
  std::string Validate() const;

  // Each axis clamped on its own (independent loops, Eq. 5).
  TetherState ClampEachAxis(const TetherState& u) const;
  // The whole vector scaled down until every axis fits, keeping its direction (Eq. 10's
  // coordination survives saturation).  Non-finite input gives zero.
  TetherState ScaleUniformly(const TetherState& u) const;
  bool Contains(const TetherState& u, double tolerance = 1e-12) const;
};

}  // namespace tetherplan::control
