// A taut tether that wraps round obstacle edges (issue 22): from the reel (the origin) through one
// contact point on each of an ordered list of straight edges to the UAV.  The tether is the
// shortest such path, a sum of distances that is convex in the contacts' positions along their
// edges: for a given sequence of edges (a homotopy class round the obstacles) the taut tether is
// unique, and found here exactly up to rounding.  The last contact is the reel of the last
// segment (the "virtual reel"): the paper's tether coordinates (Eq. 1, 2) and its singular cone
// apply to that segment about it.
//
// This is geometry only: which edges a tether wraps, and when it unwraps, is the planner's and
// the plants' (docs/model.md, "The tether round an edge").
#pragma once

#include <vector>

#include "tetherplan/model/kinematics.hpp"

namespace tetherplan::model {

// A straight edge the tether may bend round: the closed segment [a, b] (a box's edge).
struct ContactEdge {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
};

struct TetherChain {
  std::vector<Vec3> contacts;  // one per edge, the reel's side first
  std::vector<double> at;      // each contact's place along its edge: a + at (b - a), at in [0, 1]
  double length_m = 0.0;       // reel to UAV through every contact: what the reel's encoder counts
  int sweeps = 0;              // the solver's passes over the contacts

  // The last segment's reel: the last contact, or the reel itself when there is none.
  Vec3 VirtualReel() const { return contacts.empty() ? Vec3::Zero() : contacts.back(); }
  // The tether's length up to the virtual reel (paid out but wrapped, not free to move).
  double WrappedLength(const Vec3& uav) const { return length_m - (uav - VirtualReel()).norm(); }
};

// The taut tether from the origin through one point of each edge, in order, to `uav`: the
// shortest path of that kind.  Edges of zero length are fixed points.
TetherChain TautChain(const std::vector<ContactEdge>& edges, const Vec3& uav);

// The last segment in the paper's tether coordinates about the virtual reel: its length (beyond
// the last contact), its elevation and azimuth there.  VirtualReel() + ToCartesian(state) == uav.
TetherState LastSegmentState(const TetherChain& chain, const Vec3& uav);

// The angle (rad, in [0, pi]) by which the tether turns at contact i: 0 where it runs straight
// through, so that the edge holds nothing and the tether would leave it (unwrap).
double BendAngle(const TetherChain& chain, const Vec3& uav, std::size_t i);

}  // namespace tetherplan::model
