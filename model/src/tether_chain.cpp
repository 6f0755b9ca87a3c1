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

void TautChainInto(const std::vector<ContactEdge>& all, const std::vector<int>& held, const Vec3& uav, bool warm,
                   TetherChain& chain) {
  const std::size_t n = held.size();
  auto edge = [&](std::size_t i) -> const ContactEdge& { return all[static_cast<std::size_t>(held[i])]; };
  // A warm start keeps each contact's place from the last call (the same edges, the UAV moved a
  // little): the descent then needs a pass or two instead of starting from the edges' middles.
  const bool from_last = warm && chain.at.size() == n && chain.contacts.size() == n;
  chain.contacts.resize(n);
  chain.at.resize(n);
  // Block coordinate descent, each contact moved to its exact best place between its neighbours
  // (Gauss-Seidel, reel to UAV).  The length is convex in the contacts' places and each step
  // minimises it exactly in one of them, so it decreases to the minimum; the passes stop when no
  // contact moves by more than a nanometre (or after 10 000 passes, a degenerate chain).  The
  // places are kept as fractions `at` of each edge; the descent works in metres along it.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 u = edge(i).b - edge(i).a;
    const double len = u.norm();
    const double s = from_last ? chain.at[i] * len : 0.5 * len;
    chain.at[i] = s;  // metres until the end
    chain.contacts[i] = edge(i).a + s * (len > 0.0 ? Vec3(u / len) : Vec3::UnitX());
  }
  constexpr double kStillM = 1e-9;
  for (chain.sweeps = 0; chain.sweeps < 10000 && n > 0;) {
    ++chain.sweeps;
    double moved = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 u = edge(i).b - edge(i).a;
      const double len = u.norm();
      if (len <= 0.0) continue;
      const Vec3 direction = u / len;
      const Vec3& before = i == 0 ? Vec3::Zero() : chain.contacts[i - 1];
      const Vec3& after = i + 1 == n ? uav : chain.contacts[i + 1];
      const double best = BestAlongEdge(edge(i).a, direction, len, before, after);
      moved = std::max(moved, std::abs(best - chain.at[i]));
      chain.at[i] = best;
      chain.contacts[i] = edge(i).a + best * direction;
    }
    if (moved <= kStillM) break;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double len = (edge(i).b - edge(i).a).norm();
    chain.at[i] = len > 0.0 ? chain.at[i] / len : 0.0;
  }
  chain.length_m = ChainLength(chain.contacts, uav);
}

TetherChain TautChain(const std::vector<ContactEdge>& edges, const Vec3& uav) {
  std::vector<int> held(edges.size());
  for (std::size_t i = 0; i < held.size(); ++i) held[i] = static_cast<int>(i);
  TetherChain chain;
  TautChainInto(edges, held, uav, false, chain);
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

namespace {

// Where the segment [a, b] meets the triangle (p, q, r), as the fraction along the segment; < 0
// when it does not (Moller-Trumbore, the segment's ends and the triangle's edges included).
double SegmentMeetsTriangle(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q, const Vec3& r) {
  const Vec3 d = b - a, e1 = q - p, e2 = r - p;
  const Vec3 h = d.cross(e2);
  const double det = e1.dot(h);
  const double scale = d.norm() * e1.norm() * e2.norm();
  if (!(std::abs(det) > 1e-12 * scale)) return -1.0;  // parallel to the triangle's plane
  const Vec3 s = a - p;
  const double u = s.dot(h) / det;
  if (u < 0.0 || u > 1.0) return -1.0;
  const Vec3 k = s.cross(e1);
  const double v = d.dot(k) / det;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  const double t = e2.dot(k) / det;
  return t >= 0.0 && t <= 1.0 ? t : -1.0;
}

// The slack by which an edge must be farther than what a move can sweep to be left untested:
// far above the rounding of the distances, far below any clearance that matters.
constexpr double kApartSlackM = 1e-6;

}  // namespace

double SegmentSegmentDistance(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 1e-300 && e <= 1e-300) return r.norm();
  if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + s * d1 - (p2 + t * d2)).norm();
}

WrappedTether::WrappedTether(std::vector<ContactEdge> edges, double near_m)
    : edges_(std::move(edges)), near_m_(near_m) {
  for (const ContactEdge& e : edges_) {
    box_lo_.push_back(e.a.cwiseMin(e.b));
    box_hi_.push_back(e.a.cwiseMax(e.b));
  }
  near_.reserve(edges_.size());
  wrapped_.reserve(kReserved);
  turn_sign_.reserve(kReserved);
  chain_.contacts.reserve(kReserved);
  chain_.at.reserve(kReserved);
}

void WrappedTether::SetApart(const Vec3& reel, const Vec3& from) {
  near_.clear();
  for (std::size_t k = 0; k < edges_.size(); ++k)
    if (!(SegmentSegmentDistance(edges_[k].a, edges_[k].b, reel, from) > near_m_)) near_.push_back(static_cast<int>(k));
  near_left_m_ = near_m_ - kApartSlackM;
}

void WrappedTether::Reset(const Vec3& uav) {
  near_left_m_ = -1.0;
  wrapped_.clear();
  turn_sign_.clear();
  uav_ = uav;
  Tighten();
}

void WrappedTether::ResetWrapped(const Vec3& uav, const std::vector<int>& wrapped) {
  near_left_m_ = -1.0;
  wrapped_.assign(wrapped.begin(), wrapped.end());
  uav_ = uav;
  chain_.at.clear();
  Tighten();
  turn_sign_.resize(wrapped_.size());
  for (std::size_t i = 0; i < wrapped_.size(); ++i) turn_sign_[i] = Turn(i) >= 0.0 ? 1.0 : -1.0;
}

double WrappedTether::Turn(std::size_t i) const {
  const Vec3 before = i == 0 ? Vec3::Zero() : chain_.contacts[i - 1];
  const Vec3 after = i + 1 == chain_.contacts.size() ? uav_ : chain_.contacts[i + 1];
  const Vec3& c = chain_.contacts[i];
  const ContactEdge& e = edges_[static_cast<std::size_t>(wrapped_[i])];
  return (c - before).cross(after - c).dot(e.b - e.a);
}

void WrappedTether::Tighten() { TautChainInto(edges_, wrapped_, uav_, true, chain_); }

int WrappedTether::MoveTo(const Vec3& uav) {
  int events = 0;
  const std::size_t held_before = wrapped_.size();
  Vec3 from = uav_;
  // Wraps: of the edges the last segment's sweep meets, the one it meets first in the move; then
  // the rest of the sweep about that new contact, until it meets none.
  for (int guard = 0; guard < 16; ++guard) {
    const Vec3 reel = chain_.VirtualReel();
    const Vec3 f = from - reel, d = uav - from, n = f.cross(d);
    const Vec3 lo = reel.cwiseMin(from).cwiseMin(uav), hi = reel.cwiseMax(from).cwiseMax(uav);
    // The first sweep of the move tests the near edges only, while the far ones are out of its
    // reach: the segment [reel, from] has moved at most near_m - near_left_m since they were set
    // apart (its ends' moves, summed), and the sweep lies within |d| of it.  After a wrap, all.
    bool all = guard > 0 || !std::isfinite(near_m_);
    if (!all) {
      near_left_m_ -= std::max((reel - near_reel_).norm(), (from - near_from_).norm());
      if (!(near_left_m_ > d.norm())) SetApart(reel, from);
      near_reel_ = reel;
      near_from_ = from;
      all = !(near_left_m_ > d.norm());  // a move longer than near_m itself
    }
    const std::size_t count = all ? edges_.size() : near_.size();
    double first = 2.0;
    int hit = -1;
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t k = all ? j : static_cast<std::size_t>(near_[j]);
      if ((box_lo_[k].array() > hi.array()).any() || (box_hi_[k].array() < lo.array()).any()) continue;
      if (!wrapped_.empty() && wrapped_.back() == static_cast<int>(k)) continue;
      const double t = SegmentMeetsTriangle(edges_[k].a, edges_[k].b, reel, from, uav);
      if (t < 0.0) continue;
      const Vec3 x = edges_[k].a + t * (edges_[k].b - edges_[k].a) - reel;
      if (x.norm() < 1e-9) continue;  // an edge through the pivot itself (a neighbour at a corner)
      // The fraction of the move at which the segment from the reel reaches x: x parallel to f + l d.
      const double den = x.cross(d).dot(n);
      const double along = std::abs(den) > 0.0 ? std::clamp(-x.cross(f).dot(n) / den, 0.0, 1.0) : 0.0;
      if (along < first) {
        first = along;
        hit = static_cast<int>(k);
      }
    }
    if (hit < 0) break;
    wrapped_.push_back(hit);
    uav_ = from + first * d;  // where the UAV was when the tether met the edge
    Tighten();
    from = uav_;
    ++events;
  }
  uav_ = uav;
  Tighten();
  // The way each new contact turns the tether, taken where the move ends (at the wrap it runs
  // straight through the edge); an edge it does not turn round at all holds nothing.
  turn_sign_.resize(wrapped_.size());
  for (std::size_t i = held_before; i < wrapped_.size(); ++i) turn_sign_[i] = Turn(i) >= 0.0 ? 1.0 : -1.0;
  // Unwraps: a last contact held before this move that the tether now turns the other way round.
  while (!wrapped_.empty() && wrapped_.size() <= held_before && Turn(wrapped_.size() - 1) * turn_sign_.back() <= 0.0) {
    wrapped_.pop_back();
    turn_sign_.pop_back();
    Tighten();
    ++events;
  }
  return events;
}

}  // namespace tetherplan::model
