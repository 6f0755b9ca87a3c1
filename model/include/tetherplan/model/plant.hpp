// The simulated tethered UAV, as the executor and Fly() drive it: commanded rates
// u = (L-dot, theta-dot, phi-dot) in, the localiser's readings out.  A plant knows nothing of
// waypoints or controllers: what the paper observes must emerge from its physics.  Two physics
// implement it (docs/model.md): KinematicPlant (each tether coordinate lags its command) and
// DynamicPlant (a multirotor under forces with its own flight controller and a tension reel);
// PlantParams::model chooses, MakePlant builds.
#pragma once

#include <cstdint>
#include <memory>

#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/tether_sensor.hpp"

namespace tetherplan::model {

class Plant {
 public:
  virtual ~Plant() = default;

  // Starts a trial at rest at `start` (clamped into the plant's limits), seeding every random
  // stream from `seed`.  Wind and localisation drift start in their stationary distributions.
  virtual void Reset(const TetherState& start, std::uint64_t seed) = 0;
  // Holds the commanded rates until the next call.  Non-finite components count as zero.
  virtual void Command(const TetherState& rates) = 0;
  // Advances the physics by one fixed step (1 / physics_rate_hz).  Allocates nothing.
  virtual void Step() = 0;
  // The localiser's reading now (draws sensor noise).  Allocates nothing.
  virtual SensorReading Sense() = 0;

  // Ground truth: the UAV's position and its tether coordinates (of the chord from the reel).
  virtual Vec3 Position() const = 0;
  virtual TetherState Tether() const = 0;
  virtual double time_s() const = 0;
  virtual double dt_s() const = 0;
  virtual const PlantParams& params() const = 0;

  // Steps until time >= t_s.
  void AdvanceTo(double t_s) {
    // Half a step of slack so that accumulated rounding never adds an extra step.
    while (time_s() + 0.5 * dt_s() < t_s) Step();
  }
};

// The plant `params.model` names.  Throws tetherplan::Error(kMalformedInput) if `params` is invalid.
std::unique_ptr<Plant> MakePlant(const PlantParams& params);

}  // namespace tetherplan::model
