#include "optimizer_suite.hpp"

#include "paper_suite.hpp"

namespace tetherplan::cli {

const std::vector<SuiteMission>& OptimizerMissions() {
  static const std::vector<SuiteMission> missions = [] {
    std::vector<SuiteMission> m;
    const auto& paper = PaperPaths();
    m.push_back({"path1", paper[0].description, paper[0].corners, {}, planner::PlanningMode::kAuto});
    m.push_back({"path2", paper[1].description + " (flown over the reel, --planning off)", paper[1].corners, {},
                 planner::PlanningMode::kOff});
    m.push_back({"square", "a 4 m square round the reel at 1 m height, back to its start",
                 {{2, 1, 2}, {2, 1, -2}, {-2, 1, -2}, {-2, 1, 2}, {2, 1, 2}},
                 {},
                 planner::PlanningMode::kAuto});
    m.push_back({"outdoor_leg", "a 20 m leg 25 m out at 8 m height, and a 10 m climb back towards the reel",
                 {{-10, 8, 25}, {10, 8, 25}, {4, 14, 18}},
                 {},
                 planner::PlanningMode::kAuto});
    m.push_back({"zigzag", "four 1.4 m legs turning 90 deg each, at 1.2 m height",
                 {{-2, 1.2, 1.5}, {-1, 1.2, 2.5}, {0, 1.2, 1.5}, {1, 1.2, 2.5}, {2, 1.2, 1.5}},
                 {},
                 planner::PlanningMode::kAuto});
    m.push_back({"near_apex", "a horizontal diagonal at 2 m height passing 0.71 m from the reel's axis (70.5 deg)",
                 {{1.5, 2, -0.5}, {-0.5, 2, 1.5}},
                 {},
                 planner::PlanningMode::kAuto});
    m.push_back({"climb", "a climb outwards (4.2 m), then a traverse back at 3.5 m height",
                 {{1.5, 0.6, 0.5}, {3, 3.5, 1.5}, {0.5, 3.5, 3}},
                 {},
                 planner::PlanningMode::kAuto});
    // The box of issue 9's first scene, straight across the path: the planner detours it.
    planner::Scene box;
    box.singular_cone_half_angle_deg = 12.0;
    box.uav_radius_m = 0.2;
    box.obstacles.push_back(planner::Obstacle::Box({-0.4, 0.0, 0.6}, {0.4, 1.8, 1.4}));
    m.push_back({"obstacle", "(-1.5, 1, 1) to (1.5, 1, 1) through a 0.8 x 1.8 x 0.8 m box: an OMPL detour",
                 {{-1.5, 1, 1}, {1.5, 1, 1}},
                 box,
                 planner::PlanningMode::kAuto});
    return m;
  }();
  return missions;
}

std::vector<SuitePlant> OptimizerPlants(const model::PlantParams& nominal) {
  std::vector<SuitePlant> p;
  const model::PlantParams& d = nominal;
  const bool dynamic = d.model == model::PlantModel::kDynamic;
  p.push_back({"default", dynamic ? "the dynamic plant given (docs/model.md)" : "the model's plant (docs/model.md)", d});
  // Every lag, every rate and acceleration limit, and every disturbance scaled by one factor each
  // (the dynamic model's lags are its attitude and motor time constants, its limits include its
  // flight controller's speed).
  auto scaled = [&](double lags, double limits, double disturbances) {
    model::PlantParams q = d;
    q.reel_time_constant_s *= lags;
    q.airframe_time_constant_s *= lags;
    q.dynamic.attitude_time_constant_s *= lags;
    q.dynamic.motor_time_constant_s *= lags;
    for (double model::PlantParams::*f :
         {&model::PlantParams::max_length_rate_mps, &model::PlantParams::max_elevation_rate_radps,
          &model::PlantParams::max_azimuth_rate_radps, &model::PlantParams::max_length_accel_mps2,
          &model::PlantParams::max_angular_accel_radps2})
      q.*f *= limits;
    q.dynamic.max_speed_mps *= limits;
    for (double model::PlantParams::*f :
         {&model::PlantParams::gust_std_mps, &model::PlantParams::localisation_drift_std_m,
          &model::PlantParams::direction_noise_std_deg, &model::PlantParams::length_noise_std_m})
      q.*f *= disturbances;
    return q;
  };
  p.push_back({"sluggish", "lags +30 %, rate and acceleration limits -25 %, gusts, drift and noise +30 %",
               scaled(1.3, 0.75, 1.3)});
  p.push_back({"nimble", "lags -30 %, rate and acceleration limits +30 %, gusts, drift and noise -30 %",
               scaled(0.7, 1.3, 0.7)});
  model::PlantParams g = d;
  g.gust_std_mps *= 1.3;
  g.gust_time_constant_s *= 0.7;
  g.localisation_drift_std_m *= 1.3;
  g.localisation_drift_time_constant_s *= 0.7;
  g.direction_noise_std_deg *= 1.3;
  g.airframe_time_constant_s *= 1.15;
  g.dynamic.attitude_time_constant_s *= 1.15;
  g.max_azimuth_rate_radps *= 0.85;
  p.push_back({"gusty", "gusts and drift +30 % and quicker (time constants -30 %), direction noise +30 %, "
                        "airframe lag +15 %, azimuth rate -15 %",
               g});
  return p;
}

}  // namespace tetherplan::cli
