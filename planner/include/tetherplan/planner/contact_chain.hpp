// The shortest taut tether from the reel to a point round the scene's obstacles (issue 22): a
// visibility graph over points along the obstacles' edges, searched once per scene from the reel
// (Dijkstra), then per goal the best last contact; the chain found is tightened on its edges
// (model::TautChain) where that keeps every segment clear.  Boxes offer their 12 edges; a vertical
// cylinder the 8 vertical and 8 rim edges of the octagonal prism round it (its wrap approximated
// by a polygon a little longer than the circle), each edge held 1 cm outside the solid so that a
// tether bent round it does not touch it, none under the ground.
//
// This is the contact chain a plan with contacts would fly (docs/planner.md, "The design for
// tether contacts"); today it measures how much of a scene contacts would open
// (benchmarks/reachability.cpp).  Motions along it are not planned yet.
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
  // singular cone above its virtual reel.  Without contacts when the straight tether is clear.
  Chain ShortestTo(const Vec3& goal) const;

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

  Scene scene_;
  struct Point {
    Vec3 at;
    int edge;  // into edges_
  };
  std::vector<model::ContactEdge> edges_;
  std::vector<Solid> solids_;
  std::vector<Point> points_;
  std::vector<double> distance_;  // from the reel through the graph
  std::vector<int> previous_;     // the point before on that path (-1: the reel)
};

}  // namespace tetherplan::planner
