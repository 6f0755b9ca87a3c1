#include "tetherplan/planner/flight_safety.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tetherplan::planner {

std::string FlightSafety::Describe() const {
  if (!collided) return {};
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << collision_by << " touched obstacles[" << collision_obstacle << "] at " << collision_time_s << " s";
  return os.str();
}

SampleClearance ClearanceAt(const Scene& scene, const Vec3& p) {
  SampleClearance c;
  const Vec3 reel = Vec3::Zero();
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    const double uav = o.Distance(p) - scene.uav_radius_m;
    if (uav < c.uav_m) {
      c.uav_m = uav;
      c.uav_obstacle = static_cast<int>(i);
    }
    const double tether = SegmentDistance(o, reel, p);
    if (tether < c.tether_m) {
      c.tether_m = tether;
      c.tether_obstacle = static_cast<int>(i);
    }
  }
  return c;
}

FlightSafety AssessFlight(const control::FlightRecord& record, const Scene& scene) {
  FlightSafety s;
  const model::SingularCone cone = scene.cone();
  for (const control::FlightSample& sample : record.samples) {
    const Vec3& p = sample.position;
    ++s.samples;
    s.height_margin_m = std::min(s.height_margin_m, p.y() - scene.min_height_m);
    const double length = p.norm();
    s.length_margin_m = std::min(s.length_margin_m, std::min(length - scene.min_length_m, scene.max_length_m - length));
    if (cone.Contains(p)) ++s.cone_samples;
    if (scene.obstacles.empty()) continue;
    const SampleClearance c = ClearanceAt(scene, p);
    if (c.uav_m < s.uav_clearance_m) {
      s.uav_clearance_m = c.uav_m;
      s.uav_obstacle = c.uav_obstacle;
    }
    if (c.tether_m < s.tether_clearance_m) {
      s.tether_clearance_m = c.tether_m;
      s.tether_obstacle = c.tether_obstacle;
    }
    if (!s.collided && c.contact()) {
      s.collided = true;
      s.collision_time_s = sample.t_s;
      const bool uav = c.uav_m <= 0.0;
      s.collision_obstacle = uav ? c.uav_obstacle : c.tether_obstacle;
      s.collision_by = uav ? "uav" : "tether";
    }
  }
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
