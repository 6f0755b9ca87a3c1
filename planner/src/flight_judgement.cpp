#include "tetherplan/planner/flight_judgement.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tetherplan/planner/contact_chain.hpp"

namespace tetherplan::planner {

std::string FlightSafety::Describe() const {
  if (!collided) return {};
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << collision_by << " touched " << ObstacleName(collision_obstacle) << " at " << collision_time_s
     << " s";
  if (unplanned_edge >= 0) os << " (wrapped round its edge " << unplanned_edge << ", which the plan does not)";
  return os.str();
}

std::string ObstacleName(int obstacle) {
  return obstacle == FlightSafety::kGround ? std::string("the ground") : "obstacles[" + std::to_string(obstacle) + "]";
}

SampleClearance ClearanceAt(const Scene& scene, const Vec3& p) {
  SampleClearance c;
  c.ground_m = p.y() - scene.uav_radius_m;
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    c.KeepLeast({o.Distance(p) - scene.uav_radius_m, static_cast<int>(i), SegmentDistance(o, Vec3::Zero(), p),
                 static_cast<int>(i)});
  }
  return c;
}

SampleClearance ClearanceAt(const Scene& scene, const Vec3& p, const Vec3& reel, int holder) {
  SampleClearance c;
  c.ground_m = p.y() - scene.uav_radius_m;
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    const double tether = static_cast<int>(i) == holder ? FlightSafety::kNone : SegmentDistance(o, reel, p);
    c.KeepLeast({o.Distance(p) - scene.uav_radius_m, static_cast<int>(i), tether, static_cast<int>(i)});
  }
  return c;
}

// A flight's samples are 1/120 s apart, and a clearance changes by at most how far what it measures
// moved: the UAV's by |p1 - p0| (the distance to a solid is 1-Lipschitz), the tether's by the
// Hausdorff distance between its segments [r0, p0] and [r1, p1], at most max(|r1 - r0|, |p1 - p0|).
// So an obstacle whose clearance when last measured, less the movement since, is still above the
// flight's least so far (and above 0) can be neither the least nor a contact at this sample, and
// it is not measured: the tether's SegmentDistance is a ternary search of some 120 distance
// evaluations, 85 % of a 20-obstacle contact plan's time before.  The judgement is the same bits:
// a measured clearance is at least the true one (SegmentDistance's search finds a point of the
// segment), which is at least that bound (1 um of slack covers the rounding of the sums).
SampleClearance ClearanceBounds::At(const Scene& scene, const Vec3& p, const Vec3& reel, int holder,
                                    const SampleClearance& least) {
  const std::size_t n = scene.obstacles.size();
  if (uav_.size() != n) {
    uav_.assign(n, {-FlightSafety::kNone, 0.0});
    tether_.assign(n, {-FlightSafety::kNone, 0.0});
  } else {
    uav_moved_ += (p - p_).norm();
    tether_moved_ += std::max((reel - reel_).norm(), (p - p_).norm());
  }
  reel_ = reel;
  p_ = p;
  const double uav_above = std::max(least.uav_m, 0.0), tether_above = std::max(least.tether_m, 0.0);
  SampleClearance c;
  c.ground_m = p.y() - scene.uav_radius_m;
  for (std::size_t i = 0; i < n; ++i) {
    const Obstacle& o = scene.obstacles[i];
    double uav = FlightSafety::kNone, tether = FlightSafety::kNone;
    if (uav_[i].value - (uav_moved_ - uav_[i].at) - kSlack <= uav_above)
      uav_[i] = {uav = o.Distance(p) - scene.uav_radius_m, uav_moved_};
    if (static_cast<int>(i) != holder && tether_[i].value - (tether_moved_ - tether_[i].at) - kSlack <= tether_above) {
      // The closed-form bound first: where it is above the least, so is the search's value, which
      // is then neither the least nor a contact, and the bound stands in for it.
      const double below = SegmentDistanceBelow(o, reel, p) - kBelowSlackM;
      if (below - kSlack > tether_above)
        tether_[i] = {below, tether_moved_};
      else
        tether_[i] = {tether = SegmentDistance(o, reel, p), tether_moved_};
    }
    c.KeepLeast({uav, static_cast<int>(i), tether, static_cast<int>(i)});
  }
  return c;
}

namespace {

// The edges a contact flight may wrap round: the planned ones, and every edge of a pillar the plan
// wraps.  A pillar is round; the octagonal prism of its contact edges (ContactEdges) stands in for
// its surface, and where a round pillar holds a tether (its silhouette) moves round it as the
// tether moves: a tether on it that slides round onto the next facets wraps their edges (or more
// of its rim) while touching nothing but the pillar it was planned to touch.  A box's edges are
// its own: any other one is a new contact.
std::vector<int> WrappableEdges(const Scene& scene, const std::vector<int>& planned, const std::vector<int>& owner) {
  std::vector<int> out = planned;
  for (int p : planned) {
    if (p < 0 || static_cast<std::size_t>(p) >= owner.size()) continue;
    const int o = owner[static_cast<std::size_t>(p)];
    if (scene.obstacles[static_cast<std::size_t>(o)].type != Obstacle::Type::kCylinder) continue;
    for (std::size_t e = 0; e < owner.size(); ++e)
      if (owner[e] == o) out.push_back(static_cast<int>(e));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

FlightSafety AssessFlight(const control::FlightRecord& record, const Scene& scene,
                          const std::vector<int>& planned_edges) {
  FlightSafety s;
  SampleClearance least;
  const model::ConeMembership cone(scene.cone());
  // Contact flights: each edge's obstacle, the edge holding the last contact as the flight goes
  // (replayed from its events), and the first wrap the plan did not plan.
  const bool contacts = !record.contact_events.empty();
  std::vector<int> owner;
  std::vector<int> wrappable;
  if (contacts) {
    ContactEdges(scene, {}, &owner);
    wrappable = WrappableEdges(scene, planned_edges, owner);
  }
  std::vector<int> held;
  ClearanceBounds bounds;
  std::size_t next_event = 0;
  double unplanned_time = FlightSafety::kNone;
  int unplanned_edge = -1;
  for (const control::ContactEvent& e : record.contact_events)
    if (e.wrapped && !std::binary_search(wrappable.begin(), wrappable.end(), e.edge)) {
      unplanned_time = e.t_s;
      unplanned_edge = e.edge;
      break;
    }
  for (const control::FlightSample& sample : record.samples) {
    const Vec3& p = sample.position;
    ++s.samples;
    s.height_margin_m = std::min(s.height_margin_m, p.y() - scene.min_height_m);
    if (!s.collided && sample.t_s >= unplanned_time) {
      s.collided = true;
      s.collision_time_s = sample.t_s;
      const std::size_t e = static_cast<std::size_t>(unplanned_edge);
      s.collision_obstacle = e < owner.size() ? owner[e] : -1;
      s.collision_by = "tether";
      s.unplanned_edge = unplanned_edge;
    }
    if (!contacts) {
      const double length = p.norm();
      s.length_margin_m =
          std::min(s.length_margin_m, std::min(length - scene.min_length_m, scene.max_length_m - length));
      if (cone.Contains(p)) ++s.cone_samples;
    } else {
      while (next_event < record.contact_events.size() && record.contact_events[next_event].t_s <= sample.t_s) {
        const control::ContactEvent& e = record.contact_events[next_event++];
        if (e.wrapped)
          held.push_back(e.edge);
        else if (!held.empty())
          held.pop_back();
      }
      if (cone.Contains(p - sample.reel)) ++s.cone_samples;
    }
    const std::size_t last = held.empty() ? owner.size() : static_cast<std::size_t>(held.back());
    const SampleClearance c = contacts ? bounds.At(scene, p, sample.reel, last < owner.size() ? owner[last] : -1, least)
                                       : bounds.At(scene, p, Vec3::Zero(), -1, least);
    least.KeepLeast(c);
    if (!s.collided && c.contact()) {
      s.collided = true;
      s.collision_time_s = sample.t_s;
      s.collision_obstacle = c.ContactObstacle();
      s.collision_by = c.ContactBy();
    }
  }
  s.uav_clearance_m = least.uav_m;
  s.uav_obstacle = least.uav_obstacle;
  s.tether_clearance_m = least.tether_m;
  s.tether_obstacle = least.tether_obstacle;
  s.ground_clearance_m = least.ground_m;
  return s;
}

void EndAtCollision(control::FlightRecord& record, const FlightSafety& safety) {
  if (!safety.collided) return;
  record.status = control::TrialStatus::kCollision;
  record.fault = safety.Describe();
  record.time_s = safety.collision_time_s;
  auto after = std::find_if(record.samples.begin(), record.samples.end(),
                            [&](const control::FlightSample& s) { return s.t_s > safety.collision_time_s; });
  record.samples.erase(after, record.samples.end());
}

}  // namespace tetherplan::planner
