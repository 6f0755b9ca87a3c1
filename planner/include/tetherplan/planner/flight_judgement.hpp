// A flown trial judged against its scene on the ground truth (the 120 Hz log, the paper's motion
// capture): how close the UAV's sphere and its straight tether came to every obstacle, to the
// ground and to the tether's limits, how many samples were inside the singular cone, and whether
// the UAV or its tether touched an obstacle — then the trial ends `collision`, at that instant.
// A plan whose waypoints and legs are valid can still lead to a flight that hits things: the
// primitives' tracking error is 0.1-0.5 m (the paper's Fig. 8 and 11).
#pragma once

#include <algorithm>
#include <limits>
#include <string>

#include <cstdint>
#include <vector>

#include "tetherplan/control/flight.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

struct FlightSafety {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  // The obstacle index that stands for the ground (the plane y = 0 the reel stands on).
  static constexpr int kGround = -2;
  // Minimum over the samples of the UAV sphere's clearance (distance from its centre to the
  // nearest obstacle, less uav_radius; negative: the sphere overlaps it), and which.
  double uav_clearance_m = kNone;
  int uav_obstacle = -1;
  // Minimum distance from the straight tether (reel to UAV) to the nearest obstacle, and which.
  double tether_clearance_m = kNone;
  int tether_obstacle = -1;
  // Min over the samples of the UAV sphere's height above the ground, y - uav_radius (<= 0: it
  // touches the ground the reel stands on, a collision with obstacle kGround).
  double ground_clearance_m = kNone;
  double height_margin_m = kNone;  // min over the samples of y - min_height
  double length_margin_m = kNone;  // min over the samples of min(L - min_length, max_length - L)
  int cone_samples = 0;            // samples inside the singular cone
  int samples = 0;
  // The first contact: the UAV's sphere touching an obstacle or the ground, or its tether an
  // obstacle.
  bool collided = false;
  double collision_time_s = 0.0;
  int collision_obstacle = -1;
  std::string collision_by;  // "uav" or "tether"
  int unplanned_edge = -1;   // a contact flight's collision by wrapping round an edge not planned

  // "uav touched obstacles[0] at 4.52 s", "uav touched the ground at 3.10 s" (empty without a
  // collision).
  std::string Describe() const;
};

// One ground-truth position against the scene: the UAV sphere's clearance to the nearest obstacle
// and the straight tether's distance to it (kNone without obstacles), and the sphere's height
// above the ground (the tether rises from the reel on the ground: the ground is not its obstacle).
// A value <= 0 is contact.  The verification's tails are read on the obstacles' clearances only:
// a flight that touches the ground is a collision, but the ground's near misses are not
// extrapolated (every path at the paper's 1 m would fail a tail read at one flight in 33 333).
struct SampleClearance {
  double uav_m = FlightSafety::kNone;
  int uav_obstacle = -1;
  double tether_m = FlightSafety::kNone;
  int tether_obstacle = -1;
  double ground_m = FlightSafety::kNone;
  bool contact() const { return uav_m <= 0.0 || tether_m <= 0.0 || ground_m <= 0.0; }
  // What a contact touched, and with what: an obstacle by the UAV, one by the tether, the ground.
  int ContactObstacle() const {
    return uav_m <= 0.0 ? uav_obstacle : tether_m <= 0.0 ? tether_obstacle : FlightSafety::kGround;
  }
  const char* ContactBy() const { return uav_m <= 0.0 || !(tether_m <= 0.0) ? "uav" : "tether"; }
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
    ground_m = std::min(ground_m, other.ground_m);
  }
};
SampleClearance ClearanceAt(const Scene& scene, const Vec3& p);
// The same for a wrapped tether (issue 22): its last segment from the virtual reel `reel`, which
// is held by an edge of obstacle `holder` (-1: none, the reel itself) and is not judged against
// that obstacle (it runs 1 cm from it by construction).
SampleClearance ClearanceAt(const Scene& scene, const Vec3& p, const Vec3& reel, int holder);

// ClearanceAt over a flight's samples in order, each obstacle measured only where it could be below
// `least` (the flight's least so far) or a contact: a clearance changes by at most how far what it
// measures moved since it was measured (flight_judgement.cpp).  Every clearance it leaves out
// (kNone) is above max(least, 0), so the least clearances, their obstacles and the first contact
// of a flight are those of ClearanceAt bit for bit.  One per flight (the scene's obstacles fixed).
class ClearanceBounds {
 public:
  SampleClearance At(const Scene& scene, const Vec3& p, const Vec3& reel, int holder, const SampleClearance& least);

 private:
  struct Measured {
    double value, at;  // the clearance, and the movement so far when it was measured
  };
  static constexpr double kSlack = 1e-6;
  std::vector<Measured> uav_, tether_;
  double uav_moved_ = 0.0, tether_moved_ = 0.0;
  Vec3 reel_ = Vec3::Zero(), p_ = Vec3::Zero();
};

// "obstacles[3]" or "the ground".
std::string ObstacleName(int obstacle);

// Judges every sample of the record (up to its end) against the scene.  Contact flights
// (issue 22) are judged with the wrapped tether: each sample's last segment from its virtual reel
// (the segments behind the last contact only move as the contacts slide along their edges, and
// are not judged), and a wrap round an edge that is not in `planned_edges` (indices into
// ContactEdges(scene)) is the tether touching that edge's obstacle, at that instant.
FlightSafety AssessFlight(const control::FlightRecord& record, const Scene& scene,
                          const std::vector<int>& planned_edges = {});

// Ends a record that collided at its first contact: status kCollision, `fault` describing it,
// the samples after the contact dropped and time_s the contact's.  A record without a collision
// is left as it is.
void EndAtCollision(control::FlightRecord& record, const FlightSafety& safety);

}  // namespace tetherplan::planner
