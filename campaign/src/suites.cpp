#include "tetherplan/campaign/suites.hpp"

#include <iterator>

#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::campaign {

const std::vector<double>& PaperIntervals() {
  static const std::vector<double> intervals(std::begin(planner::kPaperIntervalsM), std::end(planner::kPaperIntervalsM));
  return intervals;
}

const std::vector<PaperPath>& PaperPaths() {
  // Reconstructions consistent with Sec. IV's words in the 4 x 4 x 2.5 m studio, reel at the
  // centre (data/README.md).
  static const std::vector<PaperPath> paths{
      {"path1",
       "a 3 m horizontal leg, a 90 deg turn, an ascending leg with a 3 m horizontal projection",
       {{1.5, 1.0, -1.5}, {1.5, 1.0, 1.5}, {-1.5, 2.0, 1.5}},
       {31, 13, 7, 5, 3}},
      {"path2",
       "a 3 m horizontal line passing directly above the reel, first to third quadrant of x-z",
       {{1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}},
       {16, 7, 4, 3, 2}},
  };
  return paths;
}

std::vector<Experiment> PaperExperiments() {
  using control::ControllerKind;
  std::vector<Experiment> out;
  auto add = [&](int path, ControllerKind c, bool in_paper) {
    for (double h : PaperIntervals()) out.push_back({path, c, h, in_paper});
  };
  add(0, ControllerKind::kPosition, true);
  add(0, ControllerKind::kVelocity, true);
  add(1, ControllerKind::kPosition, true);
  add(1, ControllerKind::kVelocity, false);
  add(0, ControllerKind::kComposite, false);
  add(1, ControllerKind::kComposite, false);
  return out;
}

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
  p.push_back({"sluggish", "lags +30 %, rate and acceleration limits -25 %, gusts, drift and noise +30 %",
               model::ScaledPlant(d, 1.3, 0.75, 1.3)});
  p.push_back({"nimble", "lags -30 %, rate and acceleration limits +30 %, gusts, drift and noise -30 %",
               model::ScaledPlant(d, 0.7, 1.3, 0.7)});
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

const std::vector<SuiteMission>& SafetyMissions() {
  static const std::vector<SuiteMission> missions = [] {
    std::vector<SuiteMission> m;
    planner::Scene box;
    box.singular_cone_half_angle_deg = 12.0;
    box.uav_radius_m = 0.2;
    box.obstacles = {planner::Obstacle::Box({-0.4, 0.0, 0.6}, {0.4, 1.8, 1.4})};
    m.push_back({"box_across",
                 "issue 9's 0.8 x 1.8 x 0.8 m box 0.6 m in front of the reel, straight across the path",
                 {{-1.5, 1, 1}, {1.5, 1, 1}},
                 box,
                 planner::PlanningMode::kAuto});
    planner::Scene low;
    low.uav_radius_m = 0.2;
    low.obstacles = {planner::Obstacle::Box({-0.4, 0.0, 1.2}, {0.4, 1.0, 1.6})};
    m.push_back({"tether_box",
                 "a low box between the reel and a path 2 m up: only the tether can touch it",
                 {{-1.5, 2, 3}, {1.5, 2, 3}},
                 low,
                 planner::PlanningMode::kAuto});
    planner::Scene pillar;
    pillar.obstacles = {planner::Obstacle::Cylinder({0.0, 0.0, 2.0}, 0.3, 3.0)};
    m.push_back({"pillar",
                 "a 0.3 m pillar 2 m out, straight across a path at 1.5 m",
                 {{-2, 1.5, 2}, {2, 1.5, 2}},
                 pillar,
                 planner::PlanningMode::kAuto});
    planner::Scene slot;
    slot.uav_radius_m = 0.2;
    slot.obstacles = {planner::Obstacle::Box({-1.0, 0.0, 2.0}, {1.0, 1.0, 2.4}), planner::Obstacle::Box({-1.0, 1.6, 2.0}, {1.0, 3.0, 2.4})};
    m.push_back({"slot",
                 "a path along a 0.6 m slot between two boxes (0.1 m each side of a 0.4 m UAV)",
                 {{-2, 1.3, 2.2}, {2, 1.3, 2.2}},
                 slot,
                 planner::PlanningMode::kAuto});
    return m;
  }();
  return missions;
}

std::vector<SuitePlant> SafetyPlants(const model::PlantParams& nominal) {
  std::vector<SuitePlant> plants = OptimizerPlants(nominal);
  model::PlantBandOptions band;
  band.plants = 9;
  band.fraction = 0.3;
  band.seed = 0x6a75646765ull;  // "judge": not a seed the planner's band is drawn from by default
  const std::vector<model::PlantParams> drawn = model::PlantBand(nominal, band);
  for (std::size_t k = 1; k < drawn.size(); ++k)
    plants.push_back(
        {"band" + std::to_string(k), "every field within +-30 % of the nominal plant (Latin hypercube)", drawn[k]});
  return plants;
}

planner::PlanRequest MissionRequest(const SuiteMission& m, std::uint64_t seed) {
  planner::PlanRequest r;
  r.path = m.corners;
  r.source = m.name;
  r.scene = m.scene;
  r.planning = m.planning;
  r.seed = seed;
  r.prediction_trials = 0;
  return r;
}

}  // namespace tetherplan::campaign
