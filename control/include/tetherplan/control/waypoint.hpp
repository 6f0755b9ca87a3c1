// What the executor flies: waypoints in the reel frame, each naming the primitive that flies the
// leg ending at it (the contract's plan `mode`).
#pragma once

#include <vector>

#include "tetherplan/model/kinematics.hpp"

namespace tetherplan::control {

using model::Vec3;

// The paper's two motion primitives.
enum class Primitive { kPosition, kVelocity };
const char* ToString(Primitive p);
// Parses "position" / "velocity"; false for anything else.
bool ParsePrimitive(const char* text, Primitive* out);

// Which executor flies a plan: one primitive throughout (the paper's experiments), or the
// composite that follows each waypoint's mode and falls back to position control near the
// singular cone (the paper's Sec. VI suggestion).
enum class ControllerKind { kComposite, kPosition, kVelocity };
const char* ToString(ControllerKind k);
bool ParseControllerKind(const char* text, ControllerKind* out);

// Plans with tether contacts (issue 22): a point where the planned tether bends round an
// obstacle's edge.
struct TetherContact {
  int edge = 0;            // into the scene's contact edges (planner::ContactEdges), as the plant knows them
  Vec3 at = Vec3::Zero();  // where the plan puts the contact, reel frame
};

// A chain's virtual reel (its last contact, or the reel) and the tether wrapped up to it (the
// lengths from the reel through every contact).
struct ChainReel {
  Vec3 reel = Vec3::Zero();
  double wrapped_m = 0.0;
};
ChainReel ReelOf(const std::vector<TetherContact>& chain);

struct Waypoint {
  Vec3 position = Vec3::Zero();  // reel frame, m
  Primitive mode = Primitive::kVelocity;
  double acceptance_radius_m = 0.4;  // the paper's: its best onboard localisation accuracy
  double speed_mps = 0.3;            // velocity control's alpha (Eq. 8) on the leg ending here
  // Composite only: whether the apex guard may take the leg ending here over (position control near
  // the singularity).  false: a velocity leg is flown through the apex as the paper's velocity
  // control flies it, where the plant has no trap there (the dynamic plant, docs/results.md
  // ablation 1); the optimiser chooses it when the plant-aware model says so.
  bool guarded = true;
  // The planned tether at this waypoint: the contacts it bends round, reel side first (the last is
  // the virtual reel the primitives fly about).  Empty: the straight tether.  Consecutive
  // waypoints' chains differ by at most one contact at the end (one wrap or one unwrap per leg).
  std::vector<TetherContact> contacts;
};

using WaypointList = std::vector<Waypoint>;

}  // namespace tetherplan::control
