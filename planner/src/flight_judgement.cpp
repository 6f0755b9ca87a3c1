#include "tetherplan/planner/flight_judgement.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>


namespace tetherplan::planner {

std::string FlightSafety::Describe() const {
  if (!collided) return {};
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << collision_by << " touched " << ObstacleName(collision_obstacle) << " at " << collision_time_s
     << " s";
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

FlightSafety AssessFlight(const control::FlightRecord& record, const Scene& scene) {
  FlightSafety s;
  SampleClearance least;
  const model::ConeMembership cone(scene.cone());
  for (const control::FlightSample& sample : record.samples) {
    const Vec3& p = sample.position;
    ++s.samples;
    s.height_margin_m = std::min(s.height_margin_m, p.y() - scene.min_height_m);
    const double length = p.norm();
    s.length_margin_m = std::min(s.length_margin_m, std::min(length - scene.min_length_m, scene.max_length_m - length));
    if (cone.Contains(p)) ++s.cone_samples;
    const SampleClearance c = ClearanceAt(scene, p);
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
