// The UAV's localiser, shared by both plants: the reel encoder's length and the tether angle
// sensor's direction, each with its noise, the slowly drifting offset the catenary compensation
// leaves (Xiao et al. 2018), and injected faults.  What a plant passes in is what the hardware
// sees (the paid-out length, the tether's direction at the airframe as the localiser corrected
// it); what comes out is all the controllers see.  No allocation.
#pragma once

#include <cstdint>

#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/ou_process.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/random.hpp"

namespace tetherplan::model {

// What the UAV's own sensing reports: the localiser's tether length, elevation and azimuth.
struct SensorReading {
  double time_s = 0.0;
  TetherState tether;  // may be non-finite under an injected fault
  // The same reading as the localiser's position about the reel (Eq. 1 of `tether`, before its
  // conversion to angles): for a consumer in Cartesian space (the dynamic plant's flight controller).
  Vec3 believed = Vec3::Zero();
};

class TetherSensor {
 public:
  // `drift_dt` is the step at which AdvanceDrift() is called.
  void Configure(const PlantParams& params, double drift_dt);
  // Seeds the drift (stream 2 of `seed`) and noise (stream 3) streams; the drift starts in its
  // stationary distribution.  `truth` is the reading a frozen sensor repeats if it fails at once.
  void Reset(std::uint64_t seed, const TetherState& truth);
  void AdvanceDrift() { drift_.Advance(drift_rng_); }

  // The reading at `time_s` of a tether whose encoder says `length_m` and whose direction at the
  // airframe, after the localiser's catenary correction, is `seen` (its length is ignored).
  SensorReading Read(double time_s, double length_m, const TetherState& seen) {
    return Read(time_s, length_m, Basis(seen));
  }
  // The same from the seen direction's basis (Basis(seen)), for a caller that has it at hand.
  SensorReading Read(double time_s, double length_m, const TetherBasis& seen);
  // The same reading's believed position alone (SensorReading::believed, the same noise draws):
  // for a consumer in Cartesian space, which would otherwise pay for angles it never reads.  A
  // reading is finite exactly when its believed position's norm is (Eq. 2 of a finite point is).
  Vec3 ReadBelieved(double time_s, double length_m, const TetherBasis& seen);

  const Vec3& drift_m() const { return drift_.value(); }

 private:
  SensorFault fault_ = SensorFault::kNone;
  double fault_time_s_ = 0.0;
  double direction_sigma_rad_ = 0.0, length_sigma_m_ = 0.0;
  OuProcess3 drift_;
  Rng drift_rng_, noise_rng_;
  SensorReading last_good_;
  bool last_good_angles_ = true;  // false: last_good_.tether not yet taken from last_good_.believed
};

}  // namespace tetherplan::model
