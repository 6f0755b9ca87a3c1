#include "tetherplan/planner/contact_chain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tetherplan::planner {

namespace {

using model::ContactEdge;

// The edges a box offers, `offset` outside it; none under the ground, vertical ones from it.
void BoxEdges(const Obstacle& o, double offset, std::vector<ContactEdge>& out) {
  const Vec3 lo = o.min - Vec3::Constant(offset), hi = o.max + Vec3::Constant(offset);
  const double floor = std::max(lo.y(), 0.0);
  const double ys[2] = {lo.y(), hi.y()}, xs[2] = {lo.x(), hi.x()}, zs[2] = {lo.z(), hi.z()};
  for (double y : ys) {
    if (y < 0.0) continue;
    for (double z : zs) out.push_back({Vec3(lo.x(), y, z), Vec3(hi.x(), y, z)});
    for (double x : xs) out.push_back({Vec3(x, y, lo.z()), Vec3(x, y, hi.z())});
  }
  for (double x : xs)
    for (double z : zs) out.push_back({Vec3(x, floor, z), Vec3(x, hi.y(), z)});
}

// A vertical cylinder's: the octagonal prism round it (its faces `offset` outside the circle).
void CylinderEdges(const Obstacle& o, double offset, std::vector<ContactEdge>& out) {
  constexpr int kSides = 8;
  const double r = (o.radius + offset) / std::cos(M_PI / kSides);
  const double bottom = std::max(o.base.y(), 0.0), top = o.base.y() + o.height + offset;
  auto corner = [&](int k, double y) {
    const double a = 2.0 * M_PI * k / kSides;
    return Vec3(o.base.x() + r * std::sin(a), y, o.base.z() + r * std::cos(a));
  };
  for (int k = 0; k < kSides; ++k) {
    out.push_back({corner(k, bottom), corner(k, top)});
    out.push_back({corner(k, top), corner(k + 1, top)});  // the rim, for a tether over the top
  }
}

// Whether the segment [a, b] enters the convex solid { x : n_i . x <= d_i } (Liang-Barsky
// clipping of its parameter interval by each half-space).
bool SegmentEntersPolytope(const Vec3& a, const Vec3& b, const std::vector<std::pair<Vec3, double>>& planes) {
  double lo = 0.0, hi = 1.0;
  const Vec3 d = b - a;
  for (const auto& [n, offset] : planes) {
    const double start = n.dot(a) - offset, rate = n.dot(d);
    if (std::abs(rate) < 1e-15) {
      if (start > 0.0) return false;
      continue;
    }
    const double t = -start / rate;
    if (rate > 0.0)
      hi = std::min(hi, t);
    else
      lo = std::max(lo, t);
    if (lo > hi) return false;
  }
  return true;
}

// How far inside its edges a contact solid's faces lie (ContactSolid).
constexpr double kInsideM = 0.002;

}  // namespace

ContactGraph::Solid ContactGraph::ContactSolid(const Obstacle& o, double offset) {
  // The solid whose edges the tether wraps round (the box grown by the edges' offset, the
  // cylinder's octagonal prism), 2 mm inside them so that a tether leaving one of its edges does
  // not count as entering it.
  Solid solid;
  if (o.type == Obstacle::Type::kBox) {
    const Vec3 lo = o.min - Vec3::Constant(offset - kInsideM), hi = o.max + Vec3::Constant(offset - kInsideM);
    for (int axis = 0; axis < 3; ++axis) {
      solid.planes.push_back({Vec3::Unit(axis), hi[axis]});
      solid.planes.push_back({-Vec3::Unit(axis), -lo[axis]});
    }
    return solid;
  }
  constexpr int kSides = 8;
  const double apothem = o.radius + offset - kInsideM;
  for (int k = 0; k < kSides; ++k) {
    // The face between corners k and k + 1 (CylinderEdges) faces the middle of their angles.
    const double a = 2.0 * M_PI * (k + 0.5) / kSides;
    const Vec3 n(std::sin(a), 0.0, std::cos(a));
    solid.planes.push_back({n, n.dot(Vec3(o.base.x(), 0.0, o.base.z())) + apothem});
  }
  solid.planes.push_back({Vec3::UnitY(), o.base.y() + o.height + offset - kInsideM});
  solid.planes.push_back({-Vec3::UnitY(), -(o.base.y() - offset + kInsideM)});
  return solid;
}

bool ContactGraph::Clear(const Vec3& a, const Vec3& b) const {
  if (a.y() < 0.0 || b.y() < 0.0) return false;
  for (const Obstacle& o : scene_.obstacles)
    if (o.IntersectsSegment(a, b)) return false;
  // The solids the edges bound: a tether through one would wrap round its edges in flight.
  for (const Solid& solid : solids_)
    if (SegmentEntersPolytope(a, b, solid.planes)) return false;
  return true;
}

std::vector<ContactEdge> ContactEdges(const Scene& scene, const ContactChainOptions& options, std::vector<int>* owner) {
  std::vector<ContactEdge> edges;
  if (owner) owner->clear();
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    if (o.type == Obstacle::Type::kBox)
      BoxEdges(o, options.edge_offset_m, edges);
    else
      CylinderEdges(o, options.edge_offset_m, edges);
    if (owner) owner->resize(edges.size(), static_cast<int>(i));
  }
  return edges;
}

ContactGraph::ContactGraph(const Scene& scene, const ContactChainOptions& options)
    : scene_(scene) {
  edges_ = ContactEdges(scene, options, &owner_);
  for (const Obstacle& o : scene_.obstacles) solids_.push_back(ContactSolid(o, options.edge_offset_m));
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const Vec3 d = edges_[e].b - edges_[e].a;
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / options.edge_spacing_m)));
    for (int j = 0; j <= n; ++j) {
      const Vec3 p = edges_[e].a + d * (static_cast<double>(j) / n);
      // A point inside another solid (boxes that touch) is no place for a tether.
      bool inside = false;
      for (const Obstacle& o : scene_.obstacles) inside = inside || o.Distance(p) <= 0.0;
      if (!inside) points_.push_back({p, static_cast<int>(e)});
    }
  }
  // Dijkstra from the reel over the points (dense: every pair may see each other), each pair's
  // visibility tested only when it would improve the far point.
  const std::size_t n = points_.size();
  const double inf = std::numeric_limits<double>::infinity();
  distance_.assign(n, inf);
  previous_.assign(n, -1);
  std::vector<char> done(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (Clear(Vec3::Zero(), points_[i].at)) distance_[i] = points_[i].at.norm();
  for (std::size_t round = 0; round < n; ++round) {
    std::size_t u = n;
    for (std::size_t i = 0; i < n; ++i)
      if (!done[i] && distance_[i] < inf && (u == n || distance_[i] < distance_[u])) u = i;
    if (u == n || distance_[u] > scene_.max_length_m) break;
    done[u] = 1;
    for (std::size_t v = 0; v < n; ++v) {
      if (done[v]) continue;
      const double through = distance_[u] + (points_[v].at - points_[u].at).norm();
      if (through < distance_[v] && Clear(points_[u].at, points_[v].at)) {
        distance_[v] = through;
        previous_[v] = static_cast<int>(u);
      }
    }
  }
}

ContactGraph::Chain ContactGraph::ShortestTo(const Vec3& goal) const {
  Chain out;
  const model::SingularCone cone = scene_.cone();
  auto outside_cone = [&](const Vec3& reel) { return !cone.Contains(goal - reel); };
  if (Clear(Vec3::Zero(), goal)) {
    out.tether = model::TautChain({}, goal);
    out.found = out.tether.length_m <= scene_.max_length_m && outside_cone(Vec3::Zero());
    if (!out.found) out.why = "the straight tether is longer than max_length or inside the cone";
    return out;
  }
  // The best last contact: the shortest way there, a clear last segment outside its cone, and
  // every contact held by its own obstacle (Held).  The shortest is almost always held; the next
  // ones are tried only when it is not.
  std::vector<std::pair<double, int>> order;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double length = distance_[i] + (goal - points_[i].at).norm();
    if (length <= scene_.max_length_m && outside_cone(points_[i].at)) order.push_back({length, static_cast<int>(i)});
  }
  std::sort(order.begin(), order.end());
  constexpr int kTries = 64;
  int tried = 0;
  for (const auto& [length, i] : order) {
    if (tried >= kTries) break;
    if (!Clear(points_[static_cast<std::size_t>(i)].at, goal)) continue;
    ++tried;
    Chain c = ChainThrough(i, goal, length);
    if (Held(c, goal)) return c;
  }
  out.why = tried == 0 ? "no chain of contacts within max_length reaches it"
                       : "no chain of contacts within max_length that its edges hold reaches it";
  return out;
}

ContactGraph::Chain ContactGraph::ChainThrough(int best, const Vec3& goal, double best_length) const {
  Chain out;
  const model::SingularCone cone = scene_.cone();
  auto outside_cone = [&](const Vec3& reel) { return !cone.Contains(goal - reel); };
  // The graph's chain, reel side first; consecutive points on one edge are one contact.
  std::vector<int> path;
  for (int i = best; i >= 0; i = previous_[static_cast<std::size_t>(i)]) path.push_back(i);
  std::reverse(path.begin(), path.end());
  std::vector<Vec3> graph_points;
  std::vector<double> graph_at;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Point& p = points_[static_cast<std::size_t>(path[k])];
    if (k > 0 && points_[static_cast<std::size_t>(path[k - 1])].edge == p.edge) {
      graph_points.back() = p.at;  // further along the same edge: the later point stands for both
    } else {
      out.edges.push_back(edges_[static_cast<std::size_t>(p.edge)]);
      out.edge_ids.push_back(p.edge);
      graph_points.push_back(p.at);
    }
  }
  // Tightened on its edges, kept if every segment stays clear and its last outside the cone.
  const model::TetherChain taut = model::TautChain(out.edges, goal);
  bool clear = outside_cone(taut.VirtualReel());
  Vec3 from = Vec3::Zero();
  for (const Vec3& c : taut.contacts) {
    clear = clear && Clear(from, c);
    from = c;
  }
  clear = clear && Clear(from, goal);
  if (clear && taut.length_m <= best_length + 1e-9) {
    out.tether = taut;
    out.tightened = true;
  } else {
    out.tether.contacts = graph_points;
    out.tether.length_m = best_length;
    for (std::size_t k = 0; k < graph_points.size(); ++k) {
      const Vec3 d = out.edges[k].b - out.edges[k].a;
      out.tether.at.push_back(d.squaredNorm() > 0.0 ? (graph_points[k] - out.edges[k].a).dot(d) / d.squaredNorm() : 0.0);
    }
  }
  out.found = true;
  return out;
}

bool ContactGraph::Held(const Chain& chain, const Vec3& goal) const {
  // A frictionless edge holds the tether when the pull is within the wedge of the solid's inward
  // face normals there (the octant at a box's vertex): then a probe 2 cm along the pull from the
  // contact lies strictly inside the solid whose faces pass through the edges (the contact solid
  // grown back by kInsideM).  A tether lying along a face (the next contact across it) still
  // presses into the other face; one whose pull points out past a face is not held by this
  // solid, however blocked its shortcut is by another.  And a contact at the end of a box's edge
  // is held only when the pull does not lead on past that end.
  constexpr double kProbeM = 0.02, kStrictM = 1e-6;
  const std::vector<Vec3>& contacts = chain.tether.contacts;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const Vec3& c = contacts[k];
    const Vec3 before = k == 0 ? Vec3::Zero() : contacts[k - 1];
    const Vec3 after = k + 1 < contacts.size() ? contacts[k + 1] : goal;
    const double to_before = (before - c).norm(), to_after = (after - c).norm();
    if (!(to_before > 0.0 && to_after > 0.0)) return false;
    const Vec3 pull = (before - c) / to_before + (after - c) / to_after;
    const double n = pull.norm();
    if (!(n > 1e-9)) return false;  // straight through: nothing bends round it
    const Vec3 probe = c + (kProbeM / n) * pull;
    const int e = chain.edge_ids[k];
    const int o = owner_[static_cast<std::size_t>(e)];
    const Solid& solid = solids_[static_cast<std::size_t>(o)];
    for (const auto& [normal, offset] : solid.planes)
      if (normal.dot(probe) > offset + kInsideM - kStrictM) return false;
    if (!HeldAtItsEnd(e, c, pull, n)) return false;
  }
  return true;
}

bool ContactGraph::HeldAtItsEnd(int e, const Vec3& c, const Vec3& pull, double n) const {
  // A contact at an end of its edge is at a vertex of the contact solid, and a taut tether rests
  // there only if no edge leaving that vertex leads the pull on: moving the contact a distance d
  // along a direction t shortens the tether by d (pull . t), so where that is positive (beyond
  // 3 deg of square) the tether slides off along it.  A box's own edge past its end is one such
  // edge (the tether slides on round the next edge of the corner), the corner's other edges the
  // others.  A pillar's prism stands in for a round surface: from one rim edge to the next is
  // the same contact sliding round the rim and is not judged; from the rim down a side (or from
  // a side over the rim) is the tether slipping off the top (a plan over a pillar's rim whose
  // tether slid down its side to the ground flew 1 of 5 flights complete).
  constexpr double kAtEndM = 1e-3, kSquare = 0.05;
  const model::ContactEdge& edge = edges_[static_cast<std::size_t>(e)];
  const int o = owner_[static_cast<std::size_t>(e)];
  const bool box = scene_.obstacles[static_cast<std::size_t>(o)].type == Obstacle::Type::kBox;
  const Vec3 along = (edge.b - edge.a).normalized();
  auto level = [](const model::ContactEdge& x) { return std::abs(x.b.y() - x.a.y()) <= 1e-9; };
  for (int i = 0; i < 2; ++i) {
    const Vec3& end = i == 0 ? edge.a : edge.b;
    if ((c - end).norm() > kAtEndM) continue;
    if (box && pull.dot(i == 0 ? Vec3(-along) : along) > kSquare * n) return false;
    for (std::size_t f = 0; f < edges_.size(); ++f) {
      if (static_cast<int>(f) == e || owner_[f] != o) continue;
      const model::ContactEdge& other = edges_[f];
      if (!box && level(other) == level(edge)) continue;  // round the rim, or along the side
      for (int j = 0; j < 2; ++j) {
        const Vec3& shared = j == 0 ? other.a : other.b;
        if ((shared - end).norm() > kAtEndM) continue;
        const Vec3 away = ((j == 0 ? other.b : other.a) - shared).normalized();
        if (pull.dot(away) > kSquare * n) return false;
      }
    }
  }
  return true;
}

namespace {

// A chain's tether, reel to goal, at `n` points equally spaced along it.
std::vector<Vec3> Resampled(const model::TetherChain& chain, const Vec3& goal, int n) {
  std::vector<Vec3> corners = {Vec3::Zero()};
  corners.insert(corners.end(), chain.contacts.begin(), chain.contacts.end());
  corners.push_back(goal);
  double total = 0.0;
  for (std::size_t k = 1; k < corners.size(); ++k) total += (corners[k] - corners[k - 1]).norm();
  std::vector<Vec3> out;
  std::size_t k = 1;
  double before = 0.0;  // the length up to corners[k - 1]
  for (int i = 0; i < n; ++i) {
    const double s = total * i / (n - 1);
    while (k + 1 < corners.size() && before + (corners[k] - corners[k - 1]).norm() < s) {
      before += (corners[k] - corners[k - 1]).norm();
      ++k;
    }
    const double piece = (corners[k] - corners[k - 1]).norm();
    const double u = piece > 0.0 ? std::clamp((s - before) / piece, 0.0, 1.0) : 0.0;
    out.push_back(corners[k - 1] + u * (corners[k] - corners[k - 1]));
  }
  return out;
}

}  // namespace

std::vector<ContactGraph::Chain> ContactGraph::ChainsTo(const Vec3& goal, std::size_t most, double apart_m) const {
  std::vector<Chain> out;
  const Chain first = ShortestTo(goal);
  if (!first.found || most == 0) return out;
  out.push_back(first);
  if (first.edge_ids.empty() || most == 1) return out;
  // Every other last contact in order of length; the first of each other way round kept.  (The
  // graph's shortest path to a point need not be taut on through it to the goal: checked below.)
  const model::SingularCone cone = scene_.cone();
  std::vector<std::pair<double, int>> order;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double length = distance_[i] + (goal - points_[i].at).norm();
    if (length <= scene_.max_length_m && !cone.Contains(goal - points_[i].at))
      order.push_back({length, static_cast<int>(i)});
  }
  std::sort(order.begin(), order.end());
  constexpr int kSamples = 16;
  std::vector<std::vector<Vec3>> kept = {Resampled(first.tether, goal, kSamples)};
  for (const auto& [length, i] : order) {
    if (out.size() >= most) break;
    if (!Clear(points_[static_cast<std::size_t>(i)].at, goal)) continue;
    Chain c = ChainThrough(i, goal, length);
    // Tightened: left at the graph's points it is not the tether's shape, which slides on its
    // edges to the tightened one — and that one touched something (or ChainThrough would have
    // kept it).  19 % of the other ways round random goals in cluttered.json were so, none of
    // the shortest.
    if (!c.tightened) continue;
    // Taut: each contact holds the tether (the shortcut past it is blocked, and its own solid
    // is on the inside of the bend), else the tether would slip off that edge onto another way
    // round.
    bool taut = true;
    for (std::size_t k = 0; k < c.tether.contacts.size() && taut; ++k) {
      const Vec3 before = k == 0 ? Vec3::Zero() : c.tether.contacts[k - 1];
      const Vec3 after = k + 1 < c.tether.contacts.size() ? c.tether.contacts[k + 1] : goal;
      taut = !Clear(before, after);
    }
    if (!taut || !Held(c, goal)) continue;
    const std::vector<Vec3> shape = Resampled(c.tether, goal, kSamples);
    bool distinct = true;
    for (const std::vector<Vec3>& k : kept) {
      double farthest = 0.0;
      for (int j = 0; j < kSamples; ++j) farthest = std::max(farthest, (shape[static_cast<std::size_t>(j)] - k[static_cast<std::size_t>(j)]).norm());
      distinct = distinct && farthest >= apart_m;
    }
    if (!distinct) continue;
    kept.push_back(shape);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace tetherplan::planner
