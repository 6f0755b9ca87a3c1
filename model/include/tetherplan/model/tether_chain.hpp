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

#include <utility>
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

// The least distance between the segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision
// Detection, 5.1.9), degenerate segments included.
double SegmentSegmentDistance(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2);

// The taut tether from the origin through one point of each edge, in order, to `uav`: the
// shortest path of that kind.  Edges of zero length are fixed points.
TetherChain TautChain(const std::vector<ContactEdge>& edges, const Vec3& uav);
// The same on the edges `held` (indices into `all`), into `chain`, whose storage is reused: no
// allocation once it has held that many contacts.  `warm`: start from `chain`'s places when it
// holds as many contacts (the same edges, the UAV moved a little), which converges in a pass or two.
void TautChainInto(const std::vector<ContactEdge>& all, const std::vector<int>& held, const Vec3& uav, bool warm,
                   TetherChain& chain);

// The last segment in the paper's tether coordinates about the virtual reel: its length (beyond
// the last contact), its elevation and azimuth there.  VirtualReel() + ToCartesian(state) == uav.
TetherState LastSegmentState(const TetherChain& chain, const Vec3& uav);

// The angle (rad, in [0, pi]) by which the tether turns at contact i: 0 where it runs straight
// through, so that the edge holds nothing and the tether would leave it (unwrap).
double BendAngle(const TetherChain& chain, const Vec3& uav, std::size_t i);

// The tether as the UAV moves among a scene's edges: which edges it is wrapped round, updated
// step by step.  A tether pivoting about its last contact first meets a convex solid at an edge of
// its silhouette, so the edges alone decide: the last segment wraps onto an edge it sweeps across
// (the triangle of the virtual reel and the UAV's old and new positions meets the edge), and
// leaves its last contact when it turns the other way there (BendAngle through 0: the sign of the
// turn about the edge flips).  Each step the chain is made taut again on the edges it holds.
class WrappedTether {
 public:
  // `near_m`: how far from the last segment an edge counts as near (below); infinity tests every
  // edge at every move, as the tether did before (the tests compare the two).
  explicit WrappedTether(std::vector<ContactEdge> edges = {}, double near_m = kNearM);
  // A move's sweep (the triangle reel, from, to) lies within |to - from| of the segment [reel,
  // from], and that segment moves by at most its ends' moves.  So the edges farther than near_m
  // from the last segment are set apart, and a move tests only the others until the UAV and the
  // reel together have moved near_m: the same wraps as testing every edge (the far ones cannot
  // meet the sweep), for a fraction of the cost on a scene of 20 obstacles (300 edges).
  static constexpr double kNearM = 0.1;

  // Straight to `uav`, wrapped round nothing.
  void Reset(const Vec3& uav);
  // Wrapped round `wrapped` (indices into the edges, reel side first) to `uav`, each contact
  // turning the tether the way it does there.  Allocates nothing for up to kReserved contacts.
  void ResetWrapped(const Vec3& uav, const std::vector<int>& wrapped);
  static constexpr std::size_t kReserved = 64;
  // The UAV moved from its last position to `uav`: wraps and unwraps as above.  Returns how many
  // times the tether wrapped (+1 each) and unwrapped (+1 each) in the move.  Allocates nothing
  // while the tether holds at most kReserved contacts.
  int MoveTo(const Vec3& uav);

  const std::vector<int>& wrapped() const { return wrapped_; }  // into the edges, reel side first
  const std::vector<ContactEdge>& edges() const { return edges_; }
  const TetherChain& chain() const { return chain_; }
  const Vec3& uav() const { return uav_; }

 private:
  void Tighten();
  double Turn(std::size_t i) const;  // the signed turn about contact i's edge
  std::vector<ContactEdge> edges_;
  std::vector<Vec3> box_lo_, box_hi_;  // each edge's bounding box: most edges are far from a move's sweep
  // The edges within near_m_ of the last segment when they were set apart (increasing), the
  // movement left before they must be set apart again (< 0: now), and the segment's ends at the
  // last move (MoveTo counts the movement from them).
  void SetApart(const Vec3& reel, const Vec3& from);
  double near_m_ = kNearM;
  std::vector<int> near_;
  double near_left_m_ = -1.0;
  Vec3 near_reel_ = Vec3::Zero(), near_from_ = Vec3::Zero();
  std::vector<int> wrapped_;
  std::vector<double> turn_sign_;  // each contact's turn when it wrapped
  TetherChain chain_;
  Vec3 uav_ = Vec3::Zero();
};

}  // namespace tetherplan::model
