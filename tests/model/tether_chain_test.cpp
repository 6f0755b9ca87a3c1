// The taut tether round obstacle edges (tether_chain.hpp): the shortest path through its edges,
// checked against brute force, against the optimality condition at every contact and against
// the closed form of one edge; its last segment in the paper's coordinates.
#include "tetherplan/model/tether_chain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tetherplan/model/random.hpp"

namespace tetherplan::model {
namespace {

Vec3 RandomPoint(Rng& rng, double half) {
  return Vec3(half * (2.0 * rng.Uniform01() - 1.0), half * rng.Uniform01(), half * (2.0 * rng.Uniform01() - 1.0));
}

double LengthThrough(const std::vector<Vec3>& points, const Vec3& uav) {
  double l = 0.0;
  Vec3 p = Vec3::Zero();
  for (const Vec3& c : points) {
    l += (c - p).norm();
    p = c;
  }
  return l + (uav - p).norm();
}

TEST(TautChain, WithoutContactsIsTheStraightTether) {
  const Vec3 uav(1.5, 1.0, -1.5);
  const TetherChain chain = TautChain({}, uav);
  EXPECT_TRUE(chain.contacts.empty());
  EXPECT_DOUBLE_EQ(chain.length_m, uav.norm());
  EXPECT_EQ(chain.VirtualReel(), Vec3::Zero());
  const TetherState q = LastSegmentState(chain, uav), straight = ToTether(uav).state;
  EXPECT_DOUBLE_EQ(q.length, straight.length);
  EXPECT_DOUBLE_EQ(q.elevation, straight.elevation);
  EXPECT_DOUBLE_EQ(q.azimuth, straight.azimuth);
}

// Round one edge the shortest length has a closed form: unfold the two segments into a plane.
TEST(TautChain, RoundOneEdgeMatchesTheUnfoldedStraightLine) {
  Rng rng(21);
  int interior = 0;
  for (int k = 0; k < 500; ++k) {
    const ContactEdge edge{RandomPoint(rng, 3.0), RandomPoint(rng, 3.0)};
    const Vec3 uav = RandomPoint(rng, 5.0);
    const TetherChain chain = TautChain({edge}, uav);
    ASSERT_EQ(chain.contacts.size(), 1u);
    ASSERT_GE(chain.at[0], 0.0);
    ASSERT_LE(chain.at[0], 1.0);
    // Dense search along the edge: never shorter than the chain (1 um of slack for the grid).
    double best = 1e300;
    for (int j = 0; j <= 20000; ++j) {
      const Vec3 c = edge.a + (edge.b - edge.a) * (j / 20000.0);
      best = std::min(best, c.norm() + (uav - c).norm());
    }
    EXPECT_LE(chain.length_m, best + 1e-12);
    EXPECT_NEAR(chain.length_m, best, 1e-6);
    if (chain.at[0] > 1e-6 && chain.at[0] < 1.0 - 1e-6) {
      // Inside the edge: the unfolded distance sqrt((s_B - s_A)^2 + (h_A + h_B)^2).
      const Vec3 e = (edge.b - edge.a).normalized();
      const Vec3 da = -edge.a, db = uav - edge.a;
      const double sa = da.dot(e), sb = db.dot(e);
      const double ha = (da - sa * e).norm(), hb = (db - sb * e).norm();
      EXPECT_NEAR(chain.length_m, std::hypot(sb - sa, ha + hb), 1e-9);
      ++interior;
    }
  }
  EXPECT_GT(interior, 100);
}

// Through several edges: no choice of points on the edges is shorter, and at every contact inside
// its edge the tether's pulls on it along the edge cancel (the condition of a minimum).
TEST(TautChain, ThroughSeveralEdgesNothingIsShorterAndThePullsCancelAlongEachEdge) {
  Rng rng(22);
  int interior = 0, most_sweeps = 0;
  for (int k = 0; k < 300; ++k) {
    const int n = 1 + k % 4;
    std::vector<ContactEdge> edges;
    for (int i = 0; i < n; ++i) edges.push_back({RandomPoint(rng, 4.0), RandomPoint(rng, 4.0)});
    const Vec3 uav = RandomPoint(rng, 6.0);
    const TetherChain chain = TautChain(edges, uav);
    ASSERT_EQ(static_cast<int>(chain.contacts.size()), n);
    EXPECT_LT(chain.sweeps, 10000) << "chain " << k << " did not settle";
    most_sweeps = std::max(most_sweeps, chain.sweeps);
    EXPECT_NEAR(chain.length_m, LengthThrough(chain.contacts, uav), 1e-12);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<Vec3> other;
      for (int i = 0; i < n; ++i) {
        const double t = std::clamp(chain.at[i] + 0.2 * (rng.Uniform01() - 0.5), 0.0, 1.0);
        other.push_back(edges[i].a + (edges[i].b - edges[i].a) * t);
      }
      ASSERT_GE(LengthThrough(other, uav), chain.length_m - 1e-9) << "chain " << k;
    }
    for (int i = 0; i < n; ++i) {
      const double t = chain.at[i];
      if (t < 1e-6 || t > 1.0 - 1e-6) continue;
      const Vec3 before = i == 0 ? Vec3::Zero() : chain.contacts[i - 1];
      const Vec3 after = i + 1 == n ? uav : chain.contacts[i + 1];
      const Vec3 c = chain.contacts[i];
      if ((c - before).norm() < 1e-6 || (after - c).norm() < 1e-6) continue;
      const Vec3 e = (edges[i].b - edges[i].a).normalized();
      const double pull = ((before - c).normalized() + (after - c).normalized()).dot(e);
      EXPECT_NEAR(pull, 0.0, 1e-6) << "chain " << k << " contact " << i;
      ++interior;
    }
  }
  EXPECT_GT(interior, 200);
  RecordProperty("most_sweeps", most_sweeps);
}

TEST(TautChain, TheLastSegmentIsThePapersTetherAboutTheLastContact) {
  // A tether from the reel over the top edge of a wall 1 m in front of it, to a UAV behind the wall.
  const ContactEdge top{{-1.0, 1.5, 1.0}, {1.0, 1.5, 1.0}};
  const Vec3 uav(0.5, 1.0, 2.5);
  const TetherChain chain = TautChain({top}, uav);
  ASSERT_EQ(chain.contacts.size(), 1u);
  // The contact is on the edge.
  EXPECT_NEAR(chain.contacts[0].y(), 1.5, 1e-12);
  EXPECT_NEAR(chain.contacts[0].z(), 1.0, 1e-12);
  const TetherState q = LastSegmentState(chain, uav);
  const Vec3 back = chain.VirtualReel() + ToCartesian(q);
  EXPECT_NEAR((back - uav).norm(), 0.0, 1e-12);
  EXPECT_NEAR(q.length, (uav - chain.contacts[0]).norm(), 1e-12);
  EXPECT_LT(q.elevation, 0.0);  // the last segment hangs down behind the wall
  EXPECT_NEAR(chain.WrappedLength(uav), chain.contacts[0].norm(), 1e-12);
  EXPECT_GT(BendAngle(chain, uav, 0), 0.3);
  // Raised above the wall's line of sight the tether runs straight over the edge: nothing bends.
  const Vec3 above = 3.0 * chain.contacts[0];
  EXPECT_NEAR(BendAngle(TautChain({top}, above), above, 0), 0.0, 1e-6);
  EXPECT_NEAR(TautChain({top}, above).length_m, above.norm(), 1e-9);
}

// The UAV flies round a vertical edge (a pillar's corner at (1, y, 1)) on an arc about the reel:
// the tether wraps onto it as its sweep crosses the edge, bends round it while the UAV is behind,
// and leaves it when the UAV comes back and the tether runs straight through the edge again.
TEST(WrappedTether, WrapsRoundAnEdgeItSweepsAcrossAndLeavesItComingBack) {
  const ContactEdge corner{{1.0, 0.0, 1.0}, {1.0, 3.0, 1.0}};
  WrappedTether tether({corner});
  auto at = [](double azimuth_deg) {
    const double a = azimuth_deg * kDegToRad;
    return Vec3(2.06 * std::sin(a), 1.0, 2.06 * std::cos(a));
  };
  tether.Reset(at(76.0));
  EXPECT_TRUE(tether.wrapped().empty());
  int events = 0;
  double wrapped_at = 0.0;
  for (double a = 75.0; a >= 14.0; a -= 1.0) {
    const int e = tether.MoveTo(at(a));
    if (e > 0 && wrapped_at == 0.0) wrapped_at = a;
    events += e;
    if (!tether.wrapped().empty()) {
      const TetherChain& c = tether.chain();
      EXPECT_NEAR(c.length_m, c.contacts[0].norm() + (at(a) - c.contacts[0]).norm(), 1e-12);
      EXPECT_GE(c.length_m, at(a).norm() - 1e-12);
    }
  }
  EXPECT_EQ(events, 1);
  EXPECT_NEAR(wrapped_at, 45.0, 1.0);  // the edge's own azimuth from the reel
  ASSERT_EQ(tether.wrapped().size(), 1u);
  EXPECT_GT(BendAngle(tether.chain(), at(14.0), 0), 0.3);
  EXPECT_GT(tether.chain().length_m, at(14.0).norm() + 0.1);
  // Back the way it came: one unwrap, at the same azimuth, and the tether straight again.
  events = 0;
  double unwrapped_at = 0.0;
  for (double a = 15.0; a <= 76.0; a += 1.0) {
    const int e = tether.MoveTo(at(a));
    if (e > 0 && unwrapped_at == 0.0) unwrapped_at = a;
    events += e;
  }
  EXPECT_EQ(events, 1);
  EXPECT_NEAR(unwrapped_at, 45.0, 1.0);
  EXPECT_TRUE(tether.wrapped().empty());
  EXPECT_NEAR(tether.chain().length_m, at(76.0).norm(), 1e-12);
}

// Two pillars' corners crossed in one long move wrap in the order small steps find them: the
// edge the sweep meets first in the move first.
TEST(WrappedTether, EdgesMetInOneMoveWrapInTheOrderTheSweepMeetsThem) {
  // The sweep meets the near corner (67 deg, 1 m out) first; pivoting there, the tether then
  // sweeps across the far one (45 deg, 1.8 m out).
  const std::vector<ContactEdge> corners{{{1.27, 0.0, 1.27}, {1.27, 3.0, 1.27}},
                                         {{0.92, 0.0, 0.39}, {0.92, 3.0, 0.39}}};
  auto at = [](double azimuth_deg) {
    const double a = azimuth_deg * kDegToRad;
    return Vec3(2.5 * std::sin(a), 1.0, 2.5 * std::cos(a));
  };
  WrappedTether stepped(corners), leaping(corners);
  stepped.Reset(at(80.0));
  leaping.Reset(at(80.0));
  for (double a = 79.5; a >= 20.0; a -= 0.5) stepped.MoveTo(at(a));
  EXPECT_EQ(leaping.MoveTo(at(20.0)), 2);
  ASSERT_EQ(stepped.wrapped().size(), leaping.wrapped().size());
  EXPECT_EQ(stepped.wrapped(), leaping.wrapped());
  EXPECT_EQ(stepped.wrapped(), (std::vector<int>{1, 0}));  // met first, nearest the reel in the chain
  EXPECT_NEAR(stepped.chain().length_m, leaping.chain().length_m, 1e-9);
}

// The edges of an axis-aligned box, as the planner's contact edges run (its 12 edges).
std::vector<ContactEdge> BoxEdges(const Vec3& lo, const Vec3& hi) {
  std::vector<ContactEdge> e;
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < 4; ++i) {
      Vec3 a = lo, b = lo;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      a[u] = b[u] = (i & 1) ? hi[u] : lo[u];
      a[v] = b[v] = (i & 2) ? hi[v] : lo[v];
      b[axis] = hi[axis];
      e.push_back({a, b});
    }
  return e;
}

// The near edges set apart (kNearM) wrap and unwrap exactly as testing every edge at every move:
// the same contacts, the same chain bits and the same events at every one of 40 000 moves of UAVs
// wandering round 40 seeded random scenes of boxes, in physics-sized steps and in longer ones.
TEST(WrappedTether, SettingTheFarEdgesApartChangesNoWrapNorAnyBit) {
  Rng rng(91);
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); };
  int wraps = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<ContactEdge> edges;
    for (int k = 0; k < 6; ++k) {
      const double azimuth = u(0.0, 6.2832), range = u(1.5, 4.0);
      const Vec3 lo{range * std::sin(azimuth), 0.0, range * std::cos(azimuth)};
      const std::vector<ContactEdge> box = BoxEdges(lo, lo + Vec3{u(0.3, 1.0), u(0.5, 2.5), u(0.3, 1.0)});
      edges.insert(edges.end(), box.begin(), box.end());
    }
    WrappedTether apart(edges), every(edges, std::numeric_limits<double>::infinity());
    const double step = trial % 4 == 3 ? 0.05 : 0.001;  // one scene in four in 5 cm moves
    double azimuth = u(0.0, 6.2832), radius = u(5.0, 6.0), height = u(0.5, 3.0);
    auto at = [&] { return Vec3(radius * std::sin(azimuth), height, radius * std::cos(azimuth)); };
    apart.Reset(at());
    every.Reset(at());
    double turn = u(-1.0, 1.0);
    for (int k = 0; k < 1000; ++k) {
      turn = std::clamp(turn + u(-0.2, 0.2), -1.0, 1.0);
      azimuth += turn * step / radius;
      radius = std::clamp(radius + u(-1.0, 1.0) * step, 4.5, 6.5);
      height = std::clamp(height + u(-1.0, 1.0) * step, 0.3, 3.0);
      const int a = apart.MoveTo(at()), b = every.MoveTo(at());
      ASSERT_EQ(a, b) << trial << " " << k;
      ASSERT_EQ(apart.wrapped(), every.wrapped()) << trial << " " << k;
      ASSERT_EQ(apart.chain().contacts, every.chain().contacts) << trial << " " << k;
      ASSERT_EQ(apart.chain().length_m, every.chain().length_m) << trial << " " << k;
      wraps += a;
    }
  }
  EXPECT_GE(wraps, 20);  // the wandering does wrap and unwrap
}

TEST(WrappedTether, ASweepThatPassesAboveTheEdgeDoesNotWrap) {
  // The same arc 3 m up over an edge 1 m tall: the tether passes above its top.
  WrappedTether tether({{{1.0, 0.0, 1.0}, {1.0, 1.0, 1.0}}});
  auto at = [](double azimuth_deg) {
    const double a = azimuth_deg * kDegToRad;
    return Vec3(2.06 * std::sin(a), 3.0, 2.06 * std::cos(a));
  };
  tether.Reset(at(76.0));
  int events = 0;
  for (double a = 75.0; a >= 14.0; a -= 1.0) events += tether.MoveTo(at(a));
  EXPECT_EQ(events, 0);
  EXPECT_TRUE(tether.wrapped().empty());
}

}  // namespace
}  // namespace tetherplan::model
