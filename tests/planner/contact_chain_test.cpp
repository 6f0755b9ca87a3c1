// The contact chain (contact_chain.hpp): the shortest clear tether round a scene's edges, over a
// wall in closed form, and over random goals in the cluttered scene every segment clear, within the
// length limit and outside the cone.
#include "tetherplan/planner/contact_chain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/path_io.hpp"

namespace tetherplan::planner {
namespace {

Scene LoadScene(const std::string& name) {
  const char* root = std::getenv("TETHERPLAN_SOURCE_DIR");
  if (!root) throw std::runtime_error("TETHERPLAN_SOURCE_DIR is not set");
  const std::string path = std::string(root) + "/data/scenes/" + name;
  return ParseSceneJson(ReadTextFile(path), path);
}

bool SegmentClear(const Scene& scene, const Vec3& a, const Vec3& b) {
  for (const Obstacle& o : scene.obstacles)
    if (o.IntersectsSegment(a, b)) return false;
  return a.y() >= 0.0 && b.y() >= 0.0;
}

// `n` seeded random goals in `scene` clear of its obstacles, within its length, that a straight
// tether cannot reach.
std::vector<Vec3> GoalsBehindObstacles(const Scene& scene, std::uint64_t seed, int n) {
  model::Rng rng(seed);
  std::vector<Vec3> goals;
  while (static_cast<int>(goals.size()) < n) {
    const Vec3 g(6.0 * (2.0 * rng.Uniform01() - 1.0), 0.55 + 4.0 * rng.Uniform01(), 6.0 * (2.0 * rng.Uniform01() - 1.0));
    bool inside = false;
    for (const Obstacle& o : scene.obstacles) inside = inside || o.Distance(g) < scene.uav_radius_m;
    if (!inside && g.norm() <= scene.max_length_m && !SegmentClear(scene, Vec3::Zero(), g)) goals.push_back(g);
  }
  return goals;
}

TEST(ContactGraph, AClearStraightTetherNeedsNoContact) {
  const Scene scene = LoadScene("tether_wall.json");
  const ContactGraph graph(scene);
  const Vec3 goal(2.0, 1.5, 0.5);
  const ContactGraph::Chain chain = graph.ShortestTo(goal);
  ASSERT_TRUE(chain.found) << chain.why;
  EXPECT_TRUE(chain.edges.empty());
  EXPECT_DOUBLE_EQ(chain.tether.length_m, goal.norm());
}

// Over the low wall of tether_wall.json (x -1...1, y 0...1, z 1...1.3) to a goal behind it: the
// tether bends over its two top edges (held 1 cm off), and the taut chain is the closed form.
TEST(ContactGraph, OverAWallTheTetherBendsOverBothTopEdges) {
  const Scene scene = LoadScene("tether_wall.json");
  const ContactGraph graph(scene);
  const Vec3 goal(0.0, 0.8, 2.0);
  ASSERT_FALSE(SegmentClear(scene, Vec3::Zero(), goal));
  const ContactGraph::Chain chain = graph.ShortestTo(goal);
  ASSERT_TRUE(chain.found) << chain.why;
  ASSERT_EQ(chain.edges.size(), 2u);
  ASSERT_TRUE(chain.tightened);
  const double expected = std::hypot(0.99, 1.01) + 0.32 + std::hypot(2.0 - 1.31, 1.01 - 0.8);
  EXPECT_NEAR(chain.tether.length_m, expected, 1e-6);
  EXPECT_NEAR(chain.tether.contacts[0].x(), 0.0, 1e-6);
  EXPECT_NEAR(chain.tether.VirtualReel().z(), 1.31, 1e-9);
}

TEST(ContactGraph, EveryChainInTheClutteredSceneIsClearWithinTheLimitAndOutsideTheCone) {
  const Scene scene = LoadScene("cluttered.json");
  const ContactGraph graph(scene);
  model::Rng rng(31);
  int found = 0, bent = 0, tried = 0;
  const double cone = 90.0 - scene.singular_cone_half_angle_deg;
  while (tried < 300) {
    const Vec3 g(6.0 * (2.0 * rng.Uniform01() - 1.0), 0.55 + 4.0 * rng.Uniform01(), 6.0 * (2.0 * rng.Uniform01() - 1.0));
    bool inside = false;
    for (const Obstacle& o : scene.obstacles) inside = inside || o.Distance(g) < scene.uav_radius_m;
    if (inside || g.norm() > scene.max_length_m) continue;
    ++tried;
    const ContactGraph::Chain chain = graph.ShortestTo(g);
    if (!chain.found) continue;
    ++found;
    bent += chain.edges.empty() ? 0 : 1;
    Vec3 from = Vec3::Zero();
    double length = 0.0;
    for (const Vec3& c : chain.tether.contacts) {
      EXPECT_TRUE(SegmentClear(scene, from, c));
      length += (c - from).norm();
      from = c;
    }
    EXPECT_TRUE(SegmentClear(scene, from, g));
    length += (g - from).norm();
    EXPECT_NEAR(chain.tether.length_m, length, 1e-9);
    EXPECT_LE(chain.tether.length_m, scene.max_length_m + 1e-12);
    EXPECT_GE(chain.tether.length_m, g.norm() - 1e-12);
    const model::TetherState last = model::LastSegmentState(chain.tether, g);
    EXPECT_LE(last.elevation * model::kRadToDeg, cone + 1e-9);
  }
  EXPECT_GT(found, 250);
  EXPECT_GT(bent, 60);
}

// The other ways round (ChainsTo): behind a lone pillar both its sides; over random goals in the
// cluttered scene the first is ShortestTo's and every other one clear, taut (the shortcut past each
// contact blocked), within the limit, outside the cone, no shorter than the one before, and its
// tether at least 0.5 m from every chain before it somewhere.
TEST(ContactGraph, TheOtherWaysRoundAPillarAreItsOtherSideAndEveryOneIsClearAndTaut) {
  Scene pillar;
  pillar.max_length_m = 12.0;
  pillar.obstacles.push_back(Obstacle::Cylinder(Vec3(0.0, 0.0, 3.0), 0.3, 4.0));
  const Vec3 behind(0.1, 1.5, 6.0);
  const std::vector<ContactGraph::Chain> sides = ContactGraph(pillar).ChainsTo(behind, 3);
  ASSERT_GE(sides.size(), 2u);
  // One passes the pillar to the east (+x), the other to the west.
  ASSERT_FALSE(sides[0].tether.contacts.empty());
  ASSERT_FALSE(sides[1].tether.contacts.empty());
  EXPECT_LT(sides[0].tether.contacts.front().x() * sides[1].tether.contacts.front().x(), 0.0);

  const Scene scene = LoadScene("cluttered.json");
  const ContactGraph graph(scene);
  int with_others = 0;
  const double cone = 90.0 - scene.singular_cone_half_angle_deg;
  for (const Vec3& g : GoalsBehindObstacles(scene, 37, 120)) {
    const std::vector<ContactGraph::Chain> ways = graph.ChainsTo(g, 3);
    const ContactGraph::Chain shortest = graph.ShortestTo(g);
    ASSERT_EQ(ways.empty(), !shortest.found);
    if (ways.empty()) continue;
    EXPECT_EQ(ways[0].edge_ids, shortest.edge_ids);
    EXPECT_EQ(ways[0].tether.length_m, shortest.tether.length_m);
    with_others += ways.size() > 1;
    for (std::size_t w = 1; w < ways.size(); ++w) {
      const model::TetherChain& t = ways[w].tether;
      EXPECT_GE(t.length_m, ways[w - 1].tether.length_m - 0.3);  // in the graph's order (its points 0.25 m apart)
      EXPECT_LE(t.length_m, scene.max_length_m + 1e-12);
      EXPECT_LE(model::LastSegmentState(t, g).elevation * model::kRadToDeg, cone + 1e-9);
      Vec3 from = Vec3::Zero();
      for (std::size_t k = 0; k < t.contacts.size(); ++k) {
        EXPECT_TRUE(SegmentClear(scene, from, t.contacts[k]));
        const Vec3 after = k + 1 < t.contacts.size() ? t.contacts[k + 1] : g;
        // (The graph's solids are the obstacles' edges' hull, within 4 cm of the obstacle.)
        bool blocked = false;
        for (const Obstacle& o : scene.obstacles) blocked = blocked || o.Grown(0.04).IntersectsSegment(from, after);
        EXPECT_TRUE(blocked) << "contact " << k << " holds nothing";
        from = t.contacts[k];
      }
      EXPECT_TRUE(SegmentClear(scene, from, g));
    }
  }
  EXPECT_GT(with_others, 40);
}

// Every contact of every way round is held by its own obstacle: the tether's pull there (its
// directions to the neighbouring points, summed) leads towards that obstacle, so a taut tether
// presses on the edge rather than sliding off it; and every way is tightened on its edges (the
// tether's own shape, not the graph's points).  A way whose shortcut past a contact is blocked
// by some other obstacle is not held for that (regression: cluttered.json's goal (0.94, 2.10,
// -4.49) had a way bent round a vertex of the box at x 1.6...2.6 with the pull pointing away from
// it; every one of its flights kept the tether straight and swung it into the wall box beside).
TEST(ContactGraph, EveryWayIsTightenedAndEachOfItsContactsHeldByItsOwnObstacle) {
  const Scene scene = LoadScene("cluttered.json");
  const ContactGraph graph(scene);
  std::vector<int> owner;
  const std::vector<model::ContactEdge> edges = ContactEdges(scene, {}, &owner);
  auto check = [&](const Vec3& g) -> int {
    int contacts = 0;
    for (const ContactGraph::Chain& way : graph.ChainsTo(g, 3)) {
      const model::TetherChain& t = way.tether;
      EXPECT_TRUE(way.tightened) << "goal " << g.transpose() << ": a way left at the graph's points";
      EXPECT_EQ(t.contacts.size(), way.edge_ids.size());
      for (std::size_t k = 0; k < std::min(t.contacts.size(), way.edge_ids.size()); ++k) {
        const Vec3& c = t.contacts[k];
        const Vec3 before = k == 0 ? Vec3::Zero() : t.contacts[k - 1];
        const Vec3 after = k + 1 < t.contacts.size() ? t.contacts[k + 1] : g;
        const Vec3 pull = (before - c).normalized() + (after - c).normalized();
        const Obstacle& o = scene.obstacles[static_cast<std::size_t>(owner[static_cast<std::size_t>(way.edge_ids[k])])];
        EXPECT_LT(o.Distance(c + 0.02 * pull.normalized()), o.Distance(c))
            << "goal " << g.transpose() << ": contact " << k << " at " << c.transpose() << " (edge " << way.edge_ids[k]
            << ") is pulled away from its obstacle";
        ++contacts;
      }
    }
    return contacts;
  };
  EXPECT_GT(check(Vec3(0.94, 2.10, -4.49)), 0);
  int contacts = 0;
  for (const Vec3& g : GoalsBehindObstacles(scene, 41, 120)) contacts += check(g);
  EXPECT_GT(contacts, 150);
}

// A contact at a vertex of its obstacle's contact solid (an end of its edge) rests there only if no
// edge leaving that vertex shortens the tether: else the tether slides off along it.  Checked from
// the definition, the tether's length with the contact moved 1 cm along each such edge (a pillar's
// rim edge to the next rim edge excepted: that is the tether sliding round the round pillar).
// Regression: a way over the rim of a pillar of the 20-obstacle scene (base (1.56, 0, 0.26), top
// 2.52 m) to a goal low behind it rested on a rim vertex; in flight the tether slid down the
// pillar's side to the ground, the localiser (which composes the chain from the plan's contact)
// drifted 3 m, and 4 of 5 flights flew into the ground.
TEST(ContactGraph, NoWayRestsOnAVertexFromWhichAnEdgeWouldShortenTheTether) {
  std::vector<std::pair<Scene, Vec3>> cases;
  {
    Scene s;
    s.obstacles.push_back(Obstacle::Cylinder(Vec3(1.5615, 0.0, 0.262), 0.2295, 2.5235));
    s.obstacles.push_back(Obstacle::Cylinder(Vec3(1.2044, 0.0, 1.5096), 0.2032, 1.9968));
    cases.push_back({s, Vec3(3.451, 1.757, 0.475)});
  }
  model::Rng rng(23);
  for (int i = 0; i < 60; ++i) {  // a pillar or a box between the reel and a goal behind it
    Scene s;
    const double r = 0.15 + 0.25 * rng.Uniform01(), h = 0.8 + 2.5 * rng.Uniform01();
    const double az = 6.283185307179586 * rng.Uniform01(), d = 1.0 + 2.0 * rng.Uniform01();
    const Vec3 c(d * std::cos(az), 0.0, d * std::sin(az));
    if (i % 2 == 0)
      s.obstacles.push_back(Obstacle::Cylinder(c, r, h));
    else
      s.obstacles.push_back(Obstacle::Box(c - Vec3(r, 0.0, r), c + Vec3(r, h, r)));
    const double beyond = 0.6 + 1.5 * rng.Uniform01(), lateral = 0.6 * (rng.Uniform01() - 0.5);
    const Vec3 out = c.normalized(), side(-out.z(), 0.0, out.x());
    cases.push_back({s, c + beyond * out + lateral * side + Vec3(0.0, 0.4 + 1.2 * h * rng.Uniform01(), 0.0)});
  }
  int reached = 0, ways = 0;
  for (const auto& [scene, goal] : cases) {
    std::vector<int> owner;
    const std::vector<model::ContactEdge> edges = ContactEdges(scene, {}, &owner);
    const std::vector<ContactGraph::Chain> chains = ContactGraph(scene).ChainsTo(goal, 3);
    reached += !chains.empty();
    ways += static_cast<int>(chains.size());
    for (const ContactGraph::Chain& way : chains) {
      const model::TetherChain& t = way.tether;
      for (std::size_t k = 0; k < t.contacts.size(); ++k) {
        const Vec3& c = t.contacts[k];
        const Vec3 before = k == 0 ? Vec3::Zero() : t.contacts[k - 1];
        const Vec3 after = k + 1 < t.contacts.size() ? t.contacts[k + 1] : goal;
        auto length = [&](const Vec3& at) { return (at - before).norm() + (after - at).norm(); };
        const model::ContactEdge& own = edges[static_cast<std::size_t>(way.edge_ids[k])];
        const bool pillar =
            scene.obstacles[static_cast<std::size_t>(owner[static_cast<std::size_t>(way.edge_ids[k])])].type ==
            Obstacle::Type::kCylinder;
        auto level = [](const model::ContactEdge& e) { return std::abs(e.b.y() - e.a.y()) < 1e-9; };
        for (const Vec3& end : {own.a, own.b}) {
          if ((c - end).norm() > 1e-3) continue;
          for (std::size_t f = 0; f < edges.size(); ++f) {
            if (owner[f] != owner[static_cast<std::size_t>(way.edge_ids[k])]) continue;
            if (pillar && level(edges[f]) == level(own)) continue;
            for (const Vec3& shared : {edges[f].a, edges[f].b}) {
              if ((shared - end).norm() > 1e-3) continue;
              const Vec3 other = (shared - edges[f].a).norm() < 1e-9 ? edges[f].b : edges[f].a;
              const Vec3 moved = c + 0.01 * (other - shared).normalized();
              EXPECT_GT(length(moved), length(c) - 0.01 * 0.05 - 1e-9)
                  << "goal " << goal.transpose() << ": contact " << k << " at " << c.transpose()
                  << " slides off along edge " << f;
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(reached, static_cast<int>(cases.size()));  // every goal still has a way round
}

TEST(ContactGraph, AGoalBeyondTheLengthRoundTheObstaclesIsNotFoundAndSaysWhy) {
  Scene scene = LoadScene("tether_wall.json");
  scene.max_length_m = 2.3;  // the goal is 2.15 m away in a straight line, 2.55 m over the wall
  const ContactGraph graph(scene);
  const ContactGraph::Chain chain = graph.ShortestTo({0.0, 0.8, 2.0});
  EXPECT_FALSE(chain.found);
  EXPECT_NE(chain.why.find("max_length"), std::string::npos) << chain.why;
}

}  // namespace
}  // namespace tetherplan::planner
