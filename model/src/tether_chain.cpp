#include "tetherplan/model/tether_chain.hpp"

#include <algorithm>
#include <cmath>

namespace tetherplan::model {

namespace {

// The point of the segment [a, b] (at metres s from a along e, s in [0, len]) that minimises
// |A - x| + |x - B|.  With s_X and h_X the parameter of X's projection on the line and X's
// distance from it, the sum is sqrt((s - s_A)^2 + h_A^2) + sqrt((s - s_B)^2 + h_B^2): rotating B
// about the line onto the far side of A (unfolding), the shortest path is the straight line from
// (s_A, h_A) to (s_B, -h_B), which crosses the line at s = (s_A h_B + s_B h_A) / (h_A + h_B).  The
// sum is convex in s, so the minimiser on the segment is that point clamped to it.
double BestAlongEdge(const Vec3& a, const Vec3& e, double len, const Vec3& A, const Vec3& B) {
  const Vec3 da = A - a, db = B - a;
  const double sa = da.dot(e), sb = db.dot(e);
  const double ha = (da - sa * e).norm(), hb = (db - sb * e).norm();
  const double s = ha + hb > 1e-15 ? (sa * hb + sb * ha) / (ha + hb) : 0.5 * (sa + sb);  // on the line: any between
  return std::clamp(s, 0.0, len);
}

double ChainLength(const std::vector<Vec3>& contacts, const Vec3& uav) {
  double length = 0.0;
  Vec3 previous = Vec3::Zero();
  for (const Vec3& c : contacts) {
    length += (c - previous).norm();
    previous = c;
  }
  return length + (uav - previous).norm();
}

}  // namespace

TetherChain TautChain(const std::vector<ContactEdge>& edges, const Vec3& uav) {
  TetherChain chain;
  const std::size_t n = edges.size();
  std::vector<Vec3> direction(n);
  std::vector<double> len(n), s(n);
  chain.contacts.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 u = edges[i].b - edges[i].a;
    len[i] = u.norm();
    direction[i] = len[i] > 0.0 ? Vec3(u / len[i]) : Vec3::UnitX();
    s[i] = 0.5 * len[i];
    chain.contacts[i] = edges[i].a + s[i] * direction[i];
  }
  // Block coordinate descent, each contact moved to its exact best place between its neighbours
  // (Gauss-Seidel, reel to UAV).  The length is convex in the contacts' places and each step
  // minimises it exactly in one of them, so it decreases to the minimum; the passes stop when no
  // contact moves by more than a nanometre (or after 10 000 passes, a degenerate chain).
  constexpr double kStillM = 1e-9;
  for (chain.sweeps = 0; chain.sweeps < 10000 && n > 0;) {
    ++chain.sweeps;
    double moved = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (len[i] <= 0.0) continue;
      const Vec3& before = i == 0 ? Vec3::Zero() : chain.contacts[i - 1];
      const Vec3& after = i + 1 == n ? uav : chain.contacts[i + 1];
      const double best = BestAlongEdge(edges[i].a, direction[i], len[i], before, after);
      moved = std::max(moved, std::abs(best - s[i]));
      s[i] = best;
      chain.contacts[i] = edges[i].a + s[i] * direction[i];
    }
    if (moved <= kStillM) break;
  }
  chain.at.resize(n);
  for (std::size_t i = 0; i < n; ++i) chain.at[i] = len[i] > 0.0 ? s[i] / len[i] : 0.0;
  chain.length_m = ChainLength(chain.contacts, uav);
  return chain;
}

TetherState LastSegmentState(const TetherChain& chain, const Vec3& uav) {
  return ToTether(uav - chain.VirtualReel()).state;
}

double BendAngle(const TetherChain& chain, const Vec3& uav, std::size_t i) {
  if (i >= chain.contacts.size()) return 0.0;
  const Vec3 previous = i == 0 ? Vec3::Zero() : chain.contacts[i - 1];
  const Vec3 next = i + 1 == chain.contacts.size() ? uav : chain.contacts[i + 1];
  const Vec3 in = chain.contacts[i] - previous, out = next - chain.contacts[i];
  const double norms = in.norm() * out.norm();
  if (!(norms > 0.0)) return 0.0;
  return std::acos(std::clamp(in.dot(out) / norms, -1.0, 1.0));
}

}  // namespace tetherplan::model
