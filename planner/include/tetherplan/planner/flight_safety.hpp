// A flown trial judged against its scene on the ground truth (the 120 Hz log, the paper's motion
// capture): how close the UAV's sphere and its straight tether came to every obstacle, to the
// ground and to the tether's limits, how many samples were inside the singular cone, and whether
// the UAV or its tether touched an obstacle — then the trial ends `collision`, at that instant.
// A plan whose waypoints and legs are valid can still lead to a flight that hits things: the
// primitives' tracking error is 0.1-0.5 m (the paper's Fig. 8 and 11).
#pragma once

#include <limits>
#include <string>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

struct FlightSafety {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  // Minimum over the samples of the UAV sphere's clearance (distance from its centre to the
  // nearest obstacle, less uav_radius; negative: the sphere overlaps it), and which obstacle.
  double uav_clearance_m = kNone;
  int uav_obstacle = -1;
  // Minimum distance from the straight tether (reel to UAV) to the nearest obstacle, and which.
  double tether_clearance_m = kNone;
  int tether_obstacle = -1;
  double height_margin_m = kNone;  // min over the samples of y - min_height
  double length_margin_m = kNone;  // min over the samples of min(L - min_length, max_length - L)
  int cone_samples = 0;            // samples inside the singular cone
  int samples = 0;
  // The first contact: the UAV's sphere or its tether touching an obstacle.
  bool collided = false;
  double collision_time_s = 0.0;
  int collision_obstacle = -1;
  std::string collision_by;  // "uav" or "tether"

  // "uav touched obstacles[0] at 4.52 s" (empty without a collision).
  std::string Describe() const;
};

// One ground-truth position against the scene: the UAV sphere's clearance and the straight
// tether's distance to the nearest obstacle (kNone without obstacles).  A value <= 0 is contact.
struct SampleClearance {
  double uav_m = FlightSafety::kNone;
  int uav_obstacle = -1;
  double tether_m = FlightSafety::kNone;
  int tether_obstacle = -1;
  bool contact() const { return uav_m <= 0.0 || tether_m <= 0.0; }
  // Keeps the lesser of each clearance, with its obstacle.
  void KeepLeast(const SampleClearance& other) {
    if (other.uav_m < uav_m) {
      uav_m = other.uav_m;
      uav_obstacle = other.uav_obstacle;
    }
    if (other.tether_m < tether_m) {
      tether_m = other.tether_m;
      tether_obstacle = other.tether_obstacle;
    }
  }
};
SampleClearance ClearanceAt(const Scene& scene, const Vec3& p);

// Judges every sample of the record (up to its end) against the scene.
FlightSafety AssessFlight(const control::FlightRecord& record, const Scene& scene);

// Ends a record that collided at its first contact: status kCollision, `fault` describing it,
// the samples after the contact dropped and time_s the contact's.  A record without a collision
// is left as it is.
void EndAtCollision(control::FlightRecord& record, const FlightSafety& safety);

}  // namespace tetherplan::planner
