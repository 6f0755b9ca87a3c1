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

FlightSafety AssessFlight(const control::FlightRecord& record, const Scene& scene) {
  FlightSafety s;
  const model::SingularCone cone = scene.cone();
  const Vec3 reel = Vec3::Zero();
  for (const control::FlightSample& sample : record.samples) {
    const Vec3& p = sample.position;
    ++s.samples;
    s.height_margin_m = std::min(s.height_margin_m, p.y() - scene.min_height_m);
    const double length = p.norm();
    s.length_margin_m = std::min(s.length_margin_m, std::min(length - scene.min_length_m, scene.max_length_m - length));
    if (cone.Contains(p)) ++s.cone_samples;
    for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
      const Obstacle& o = scene.obstacles[i];
      const double uav = o.Distance(p) - scene.uav_radius_m;
      if (uav < s.uav_clearance_m) {
        s.uav_clearance_m = uav;
        s.uav_obstacle = static_cast<int>(i);
      }
      const double tether = SegmentDistance(o, reel, p);
      if (tether < s.tether_clearance_m) {
        s.tether_clearance_m = tether;
        s.tether_obstacle = static_cast<int>(i);
      }
      if (!s.collided && (uav <= 0.0 || tether <= 0.0)) {
        s.collided = true;
        s.collision_time_s = sample.t_s;
        s.collision_obstacle = static_cast<int>(i);
        s.collision_by = uav <= 0.0 ? "uav" : "tether";
      }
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
