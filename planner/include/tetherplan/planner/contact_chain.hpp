// The shortest taut tether from the reel to a point round the scene's obstacles (issue 22): a
// visibility graph over points along the obstacles' edges, searched once per scene from the reel
// (Dijkstra), then per goal the best last contact; the chain found is tightened on its edges
// (model::TautChain) where that keeps every segment clear.  Boxes offer their 12 edges; a vertical
// cylinder the 8 vertical and 8 rim edges of the octagonal prism round it (its wrap approximated
// by a polygon a little longer than the circle), each edge held 1 cm outside the solid so that a
// tether bent round it does not touch it, none under the ground.
//
// These are the chains a plan with contacts flies (contact_plan.hpp; docs/planner.md, "Tether
// contacts"): the shortest, and other ways round the obstacles (ChainsTo) for when the shortest
// cannot be flown clear.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tetherplan/model/tether_chain.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

struct ContactChainOptions {
  double edge_offset_m = 0.01;   // the edges' distance outside their solid
  double edge_spacing_m = 0.25;  // the graph's points along each edge (at most this far apart)
};

// The edges a scene's obstacles offer a tether, in a fixed order (obstacle by obstacle): what a
// plan's contacts index (control::TetherContact::edge) and what the plant wraps round.
// `owner`, if given, gets each edge's obstacle (an index into scene.obstacles).
std::vector<model::ContactEdge> ContactEdges(const Scene& scene, const ContactChainOptions& options = {},
                                             std::vector<int>* owner = nullptr);

// A scene's contact graph: the edge points and every point's shortest tether from the reel.
class ContactGraph {
 public:
  explicit ContactGraph(const Scene& scene, const ContactChainOptions& options = {});

  struct Chain {
    bool found = false;
    std::vector<model::ContactEdge> edges;  // the edges it bends round, the reel's side first
    std::vector<int> edge_ids;              // the same, as indices into ContactEdges(scene)
    model::TetherChain tether;              // its taut shape on them
    bool tightened = false;                 // the taut shape kept every segment clear (else the graph's points)
    std::string why;                        // when not found
  };
  // The shortest chain to `goal` within the scene's max_length whose last segment is outside the
  // singular cone above its virtual reel and whose every contact is held by its own obstacle
  // (Held).  Without contacts when the straight tether is clear.
  Chain ShortestTo(const Vec3& goal) const;
  // Up to `most` chains to `goal` that go different ways round the obstacles, the shortest
  // first (ShortestTo's is the first): each the graph's shortest through another last contact,
  // kept when it is tightened on its edges, taut and held (every contact's shortcut blocked, its
  // pull into its own obstacle), and its tether (reel, contacts, goal, compared at 16 points
  // spaced alike along each) is at least `apart_m` from every chain kept before it somewhere — a
  // pillar's other side, say, not the next vertex of its prism.  Empty when ShortestTo finds none;
  // the straight tether alone when it is clear.
  std::vector<Chain> ChainsTo(const Vec3& goal, std::size_t most, double apart_m = 0.5) const;

  std::size_t points() const { return points_.size(); }

 private:
  // A segment is clear when it touches no obstacle and enters no contact solid: the convex solid
  // the obstacle's edges bound (a box grown by the edges' offset, a cylinder's octagonal prism),
  // 2 mm inside its edges.  The plant's tether wraps round those edges (model::WrappedTether), so
  // a chain clear of the solids is the chain it flies, not one more vertex of a pillar's prism.
  bool Clear(const Vec3& a, const Vec3& b) const;
  struct Solid {
    std::vector<std::pair<Vec3, double>> planes;  // n . x <= d inside
  };
  static Solid ContactSolid(const Obstacle& o, double offset);
  // The chain whose last contact is point `last`, `length` long on the graph: tightened on its
  // edges where that keeps it clear.
  Chain ChainThrough(int last, const Vec3& goal, double length) const;
  // Whether every contact of `chain` is held by its own obstacle: the tether's pull there (the
  // sum of its directions to the neighbouring points) presses into the solid whose edge it lies
  // on.  A contact whose shortcut is blocked by some other obstacle but whose own solid is on the
  // outside of the bend holds nothing: the tether in flight never wraps it (docs/planner.md).
  bool Held(const Chain& chain, const Vec3& goal) const;
  // Whether contact `c` on edge `e`, pulled by `pull` (of norm n), stays on that edge at its
  // ends: no edge leaving the vertex it sits on leads the pull on (a box's own edge past its end
  // included).  True away from the ends.
  bool HeldAtItsEnd(int e, const Vec3& c, const Vec3& pull, double n) const;

  Scene scene_;
  struct Point {
    Vec3 at;
    int edge;  // into edges_
  };
  std::vector<model::ContactEdge> edges_;
  std::vector<int> owner_;  // each edge's obstacle (into scene_.obstacles and solids_)
  std::vector<Solid> solids_;
  std::vector<Point> points_;
  std::vector<double> distance_;  // from the reel through the graph
  std::vector<int> previous_;     // the point before on that path (-1: the reel)
};

}  // namespace tetherplan::planner
