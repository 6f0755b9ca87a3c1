// Flights judged against their scene on the ground truth: clearances, the collision status.
#include "tetherplan/planner/flight_judgement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tetherplan/planner/contact_chain.hpp"

#include "tetherplan/model/random.hpp"

namespace tetherplan::planner {
namespace {

constexpr auto Box = &Obstacle::Box;

// A straight flight from a to b at 1 m/s, logged every 10 ms.
control::FlightRecord Line(const Vec3& a, const Vec3& b) {
  control::FlightRecord r;
  const double length = (b - a).norm();
  const int n = static_cast<int>(length / 0.01);
  for (int k = 0; k <= n; ++k) {
    control::FlightSample s;
    s.t_s = 0.01 * k;
    s.position = a + (b - a) * (static_cast<double>(k) / n);
    r.samples.push_back(s);
  }
  r.time_s = r.samples.back().t_s;
  return r;
}

TEST(AssessFlight, UavThatGrazesABoxCollidesWhenItsSphereTouches) {
  Scene scene;
  scene.uav_radius_m = 0.2;
  scene.obstacles = {Box({-0.4, 0.0, 0.6}, {0.4, 1.8, 1.4})};
  // At x = 0 the line z = 0.45 passes 0.15 m from the box's face z = 0.6: the 0.2 m sphere overlaps.
  control::FlightRecord r = Line({-1.5, 1.0, 0.45}, {1.5, 1.0, 0.45});
  const FlightSafety s = AssessFlight(r, scene);
  EXPECT_TRUE(s.collided);
  EXPECT_EQ(s.collision_by, "uav");
  EXPECT_EQ(s.collision_obstacle, 0);
  EXPECT_NEAR(s.uav_clearance_m, -0.05, 1e-9);
  // First contact where the sphere reaches the box's corner region: x = -0.4 - sqrt(0.2^2 - 0.15^2).
  const double x_contact = -0.4 - std::sqrt(0.04 - 0.0225);
  EXPECT_NEAR(s.collision_time_s, x_contact + 1.5, 0.011);
  EndAtCollision(r, s);
  EXPECT_EQ(r.status, control::TrialStatus::kCollision);
  EXPECT_STREQ(control::ToString(r.status), "collision");
  EXPECT_NE(r.fault.find("uav touched obstacles[0]"), std::string::npos);
  EXPECT_DOUBLE_EQ(r.time_s, s.collision_time_s);
  EXPECT_DOUBLE_EQ(r.samples.back().t_s, s.collision_time_s);
  // Just outside: 0.21 m from the face, no contact, clearance 0.01 m.
  const FlightSafety clear = AssessFlight(Line({-1.5, 1.0, 0.39}, {1.5, 1.0, 0.39}), scene);
  EXPECT_FALSE(clear.collided);
  EXPECT_NEAR(clear.uav_clearance_m, 0.01, 1e-9);
}

TEST(AssessFlight, TetherThroughALowBoxIsACollisionTheUavAloneWouldNotSee) {
  Scene scene;
  scene.uav_radius_m = 0.2;
  scene.obstacles = {Box({-1.0, 0.0, 1.0}, {1.0, 0.5, 1.3})};  // low, between the reel and the path
  const FlightSafety s = AssessFlight(Line({-1.5, 1.2, 2.5}, {1.5, 1.2, 2.5}), scene);
  EXPECT_GT(s.uav_clearance_m, 0.3);
  EXPECT_TRUE(s.collided);
  EXPECT_EQ(s.collision_by, "tether");
  EXPECT_DOUBLE_EQ(s.tether_clearance_m, 0.0);
}

// A contact flight's wraps: round a planned edge nothing; round any other edge of a planned pillar
// (its octagonal prism stands in for a round surface the tether slides round) nothing; round a
// box's edge next to a planned one, or an edge of a pillar the plan does not wrap, a collision of
// the tether with that obstacle.
TEST(AssessFlight, AWrapRoundAPlannedPillarIsTheSameContactAndABoxsNextEdgeIsNot) {
  Scene scene;
  scene.obstacles = {Obstacle::Cylinder({0.0, 0.0, 3.0}, 0.3, 3.0), Box({3.0, 0.0, 3.0}, {4.0, 2.0, 4.0}),
                     Obstacle::Cylinder({-3.0, 0.0, 3.0}, 0.3, 3.0)};
  std::vector<int> owner;
  const std::vector<model::ContactEdge> edges = ContactEdges(scene, {}, &owner);
  auto first_of = [&](int obstacle) {
    return static_cast<int>(std::find(owner.begin(), owner.end(), obstacle) - owner.begin());
  };
  const int pillar = first_of(0), box = first_of(1), other_pillar = first_of(2);
  const int pillar_last = first_of(1) - 1;  // the pillar's last edge, across its prism from its first
  int box_next = -1;  // a box edge that shares an end with the planned one
  for (std::size_t e = 0; e < edges.size() && box_next < 0; ++e) {
    const auto& x = edges[static_cast<std::size_t>(box)];
    const auto& y = edges[e];
    if (owner[e] == 1 && static_cast<int>(e) != box &&
        std::min({(x.a - y.a).norm(), (x.a - y.b).norm(), (x.b - y.a).norm(), (x.b - y.b).norm()}) < 1e-9)
      box_next = static_cast<int>(e);
  }
  ASSERT_GE(box_next, 0);
  ASSERT_EQ(owner[static_cast<std::size_t>(pillar_last)], 0);
  auto judged = [&](int wrapped, const std::vector<int>& planned) {
    control::FlightRecord r = Line({-2.0, 1.5, 1.0}, {2.0, 1.5, 1.0});  // clear of every obstacle
    r.contact_events.push_back({0.5, wrapped, true, edges[static_cast<std::size_t>(wrapped)].a});
    return AssessFlight(r, scene, planned);
  };
  EXPECT_FALSE(judged(pillar, {pillar}).collided);
  EXPECT_FALSE(judged(pillar_last, {pillar}).collided) << judged(pillar_last, {pillar}).Describe();
  const FlightSafety other = judged(other_pillar, {pillar});
  EXPECT_TRUE(other.collided);
  EXPECT_EQ(other.collision_obstacle, 2);
  EXPECT_EQ(other.unplanned_edge, other_pillar);
  EXPECT_FALSE(judged(box, {box}).collided);
  const FlightSafety next = judged(box_next, {box});
  EXPECT_TRUE(next.collided);
  EXPECT_EQ(next.collision_obstacle, 1);
  EXPECT_EQ(next.collision_by, "tether");
  // Planned round the box, a wrap round the pillar is a collision too.
  EXPECT_TRUE(judged(pillar, {box}).collided);
}

TEST(AssessFlight, MarginsToTheGroundTheTetherLimitsAndTheCone) {
  Scene scene;  // min_height 0.3, tether 0.5-45 m, cone 10 deg
  const FlightSafety s = AssessFlight(Line({1.0, 0.5, 0.0}, {0.1, 2.0, 0.0}), scene);
  EXPECT_NEAR(s.height_margin_m, 0.2, 1e-9);
  // The line's closest approach to the reel: |a x d| / |d| with d = (-0.9, 1.5) in x-y.
  EXPECT_NEAR(s.length_margin_m, (1.0 * 1.5 + 0.5 * 0.9) / std::hypot(0.9, 1.5) - 0.5, 1e-4);
  EXPECT_GT(s.cone_samples, 0);  // the end, (0.1, 2, 0), is at 87 deg
  EXPECT_FALSE(s.collided);
  EXPECT_EQ(s.uav_obstacle, -1);
  EXPECT_TRUE(std::isinf(s.uav_clearance_m));
}

// The ground the reel stands on is an obstacle for the UAV's sphere: y <= uav_radius is contact,
// with or without obstacles in the scene; just above it is not.
TEST(AssessFlight, TheUavSphereTouchingTheGroundIsACollision) {
  Scene scene;  // uav_radius 0.25, no obstacles
  const FlightSafety low = AssessFlight(Line({1.0, 1.0, 1.0}, {2.0, 0.24, 1.0}), scene);
  EXPECT_TRUE(low.collided);
  EXPECT_EQ(low.collision_by, "uav");
  EXPECT_EQ(low.collision_obstacle, FlightSafety::kGround);
  EXPECT_NE(low.Describe().find("uav touched the ground at"), std::string::npos) << low.Describe();
  EXPECT_LE(low.ground_clearance_m, 0.0);
  const FlightSafety above = AssessFlight(Line({1.0, 1.0, 1.0}, {2.0, 0.26, 1.0}), scene);
  EXPECT_FALSE(above.collided);
  EXPECT_NEAR(above.ground_clearance_m, 0.01, 1e-9);
  EXPECT_TRUE(std::isinf(above.uav_clearance_m));  // the obstacles' clearance: none
}

// AssessFlight skips the tether's SegmentDistance to an obstacle that its last measured clearance,
// less how far the tether moved since, keeps above the flight's least so far.  Its judgement must
// be the exhaustive one bit for bit: every sample's ClearanceAt over every obstacle, on 60 seeded
// random scenes and flights that wander through and past the obstacles, half of them contact
// flights whose virtual reel jumps from edge to edge (the holder not judged, as in flight).
TEST(AssessFlight, ItsBoundedJudgementIsTheExhaustiveOneBitForBit) {
  model::Rng rng(77);
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); };
  int collided = 0, contact_flights = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Scene scene;
    scene.uav_radius_m = 0.2;
    for (int k = 0; k < 8; ++k) {
      const Vec3 lo{u(-7, 7), 0.0, u(1, 11)};
      scene.obstacles.push_back(k % 2 ? Box(lo, lo + Vec3{u(0.2, 1.5), u(0.5, 3), u(0.2, 1.5)})
                                      : Obstacle::Cylinder(lo, u(0.1, 0.5), u(0.5, 3)));
    }
    std::vector<int> owner;
    const std::vector<model::ContactEdge> edges = ContactEdges(scene, {}, &owner);
    const bool contacts = trial % 2 == 1;
    control::FlightRecord r;
    Vec3 p{u(-3, 3), u(0.5, 2.5), u(0.5, 6)}, v = Vec3::Zero(), reel = Vec3::Zero();
    std::vector<int> planned, held;
    for (int k = 0; k < 3000; ++k) {
      control::FlightSample sample;
      sample.t_s = 0.01 * k;
      v += Vec3{u(-0.3, 0.3), u(-0.2, 0.2), u(-0.3, 0.3)};
      v *= std::min(1.0, 1.5 / std::max(v.norm(), 1e-9));  // at most 1.5 m/s
      p += 0.01 * v;
      p.y() = std::clamp(p.y(), 0.3, 3.5);
      sample.position = p;
      if (contacts && k % 500 == 250) {  // a wrap, or an unwrap, the reel jumping with it
        const bool wrap = held.empty() || rng.Uniform01() < 0.6;
        int edge = static_cast<int>(rng.Uniform01() * static_cast<double>(edges.size()));
        if (!wrap) edge = held.back();
        if (wrap) {
          held.push_back(edge);
          planned.push_back(edge);
        } else {
          held.pop_back();
        }
        reel = held.empty() ? Vec3::Zero() : edges[static_cast<std::size_t>(held.back())].a;
        r.contact_events.push_back({sample.t_s, edge, wrap, reel});
      }
      sample.reel = reel;
      r.samples.push_back(sample);
    }
    r.time_s = r.samples.back().t_s;
    std::sort(planned.begin(), planned.end());
    planned.erase(std::unique(planned.begin(), planned.end()), planned.end());
    contact_flights += contacts ? 1 : 0;

    // The exhaustive judgement: every sample, every obstacle.
    SampleClearance least;
    bool hit = false;
    double hit_time = 0.0;
    int hit_obstacle = -1;
    std::string hit_by;
    std::vector<int> replay;
    std::size_t next = 0;
    for (const control::FlightSample& sample : r.samples) {
      while (next < r.contact_events.size() && r.contact_events[next].t_s <= sample.t_s) {
        const control::ContactEvent& e = r.contact_events[next++];
        if (e.wrapped)
          replay.push_back(e.edge);
        else
          replay.pop_back();
      }
      const int holder = replay.empty() ? -1 : owner[static_cast<std::size_t>(replay.back())];
      const SampleClearance c =
          contacts ? ClearanceAt(scene, sample.position, sample.reel, holder) : ClearanceAt(scene, sample.position);
      least.KeepLeast(c);
      if (!hit && c.contact()) {
        hit = true;
        hit_time = sample.t_s;
        hit_obstacle = c.ContactObstacle();
        hit_by = c.ContactBy();
      }
    }
    const FlightSafety s = AssessFlight(r, scene, planned);
    EXPECT_EQ(s.uav_clearance_m, least.uav_m) << trial;
    EXPECT_EQ(s.uav_obstacle, least.uav_obstacle) << trial;
    EXPECT_EQ(s.tether_clearance_m, least.tether_m) << trial;
    EXPECT_EQ(s.tether_obstacle, least.tether_obstacle) << trial;
    EXPECT_EQ(s.ground_clearance_m, least.ground_m) << trial;
    ASSERT_EQ(s.collided, hit) << trial;
    if (hit) {
      ++collided;
      EXPECT_EQ(s.collision_time_s, hit_time) << trial;
      EXPECT_EQ(s.collision_obstacle, hit_obstacle) << trial;
      EXPECT_EQ(s.collision_by, hit_by) << trial;
    }
  }
  EXPECT_EQ(contact_flights, 30);
  EXPECT_GE(collided, 10);  // the flights do touch things,
  EXPECT_LE(collided, 50);  // and not all of them
}

TEST(SegmentDistance, MatchesBruteForceOverRandomSegments) {
  model::Rng rng(31);
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); };
  for (int k = 0; k < 2000; ++k) {
    Obstacle o;
    if (k % 2 == 0) {
      const Vec3 lo{u(-1, 1), u(0, 1), u(-1, 1)};
      o = Box(lo, lo + Vec3{u(0.1, 1), u(0.1, 1), u(0.1, 1)});
    } else {
      const Vec3 base{u(-1, 1), u(0, 1), u(-1, 1)};
      const double radius = u(0.1, 0.6);
      o = Obstacle::Cylinder(base, radius, u(0.2, 2));
    }
    const Vec3 a{u(-3, 3), u(0, 3), u(-3, 3)}, b{u(-3, 3), u(0, 3), u(-3, 3)};
    double brute = 1e300;
    for (int i = 0; i <= 20000; ++i) brute = std::min(brute, o.Distance(a + (b - a) * (i / 20000.0)));
    const double d = SegmentDistance(o, a, b);
    EXPECT_LE(d, brute + 1e-9);
    EXPECT_NEAR(d, brute, 1e-3 * (b - a).norm() + 1e-9) << k;
  }
}

// The closed-form bound that spares the search: never above it (beyond rounding), for a box equal to
// it, for a pillar equal to it where the segment passes its side between the caps; over random
// segments, a third of them parallel to an axis (a direction component exactly 0) and some through
// the solid.
TEST(SegmentDistanceBelow, BoundsTheSearchFromBelowAndIsExactForBoxes) {
  model::Rng rng(32);
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); };
  int touching = 0, side = 0;
  for (int k = 0; k < 4000; ++k) {
    Obstacle o;
    if (k % 2 == 0) {
      const Vec3 lo{u(-1, 1), u(0, 1), u(-1, 1)};
      o = Box(lo, lo + Vec3{u(0.1, 1), u(0.1, 1), u(0.1, 1)});
    } else {
      o = Obstacle::Cylinder({u(-1, 1), u(0, 1), u(-1, 1)}, u(0.1, 0.6), u(0.2, 2));
    }
    const Vec3 a{u(-3, 3), u(0, 3), u(-3, 3)};
    Vec3 b{u(-3, 3), u(0, 3), u(-3, 3)};
    if (k % 3 == 1) b[k % 9 / 3] = a[k % 9 / 3];
    const double search = SegmentDistance(o, a, b), below = SegmentDistanceBelow(o, a, b);
    touching += search == 0.0 ? 1 : 0;
    EXPECT_LE(below, search + kBelowSlackM) << k;
    EXPECT_GE(below, 0.0) << k;
    if (o.type == Obstacle::Type::kBox) {
      EXPECT_NEAR(below, search, 1e-9) << k;
    }
  }
  EXPECT_GE(touching, 100);
  for (int k = 0; k < 500; ++k) {  // horizontal segments beside a pillar, between its caps
    const Obstacle o = Obstacle::Cylinder({u(-1, 1), 0.0, u(-1, 1)}, u(0.1, 0.6), 2.0);
    const double y = u(0.1, 1.9);
    const Vec3 a{u(-3, 3), y, u(-3, 3)}, b{u(-3, 3), y, u(-3, 3)};
    const double search = SegmentDistance(o, a, b);
    if (search == 0.0) continue;
    ++side;
    EXPECT_NEAR(SegmentDistanceBelow(o, a, b), search, 1e-7) << k;
  }
  EXPECT_GE(side, 200);
}

TEST(SceneToJson, RoundTripsEveryField) {
  Scene s;
  s.min_length_m = 0.7;
  s.max_length_m = 30;
  s.singular_cone_half_angle_deg = 12.5;
  s.min_height_m = 0.1;
  s.uav_radius_m = 0.3;
  s.obstacles = {Box({-0.4, 0, 0.6}, {0.4, 1.8, 1.4})};
  s.obstacles.push_back(Obstacle::Cylinder({1, 0, 2}, 0.25, 2.5));
  const std::string json = SceneToJson(s);
  const Scene back = ParseSceneJson(json, "scene");
  EXPECT_EQ(SceneToJson(back), json);
  EXPECT_EQ(back.obstacles.size(), 2u);
  EXPECT_EQ(back.obstacles[1].radius, 0.25);
  EXPECT_EQ(back.singular_cone_half_angle_deg, 12.5);
}

}  // namespace
}  // namespace tetherplan::planner
