#include "safety_suite.hpp"

#include "tetherplan/model/plant_band.hpp"

namespace tetherplan::cli {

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

}  // namespace tetherplan::cli
