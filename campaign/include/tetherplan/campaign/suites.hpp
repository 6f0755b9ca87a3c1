// The suites' missions and plants, defined once for the command line (bench --suite paper,
// optimizer, safety), the tests, the benchmarks and the Python module: embedded, so that they need
// no data files.
//
// The paper's experiments (Sec. IV), embedded so that `tetherplan bench` and `./run.sh` need no
// data files.  data/paths/ holds the same paths as CSV, with their provenance in data/README.md.
//
// `bench --suite optimizer`: the missions and plants the optimised plan is proven on, embedded so
// that the suite needs no data files.  The optimiser never sees the plant a mission is judged in:
// it plans for the default plant (and its band); the fifteen uniform plans are chosen in hindsight
// in the judging plant itself, on seeds kept apart from the evaluation.
//
// `bench --suite safety`: the obstacle scenes every plan must fly without touching anything, and
// the plants it is judged in.  Embedded, so that the suite needs no data files; the tests fly the
// same scenes (tests/campaign/safety_suite_test.cpp).
//
// The built-in campaigns `paper` and `optimizer` (campaign.hpp) fly the same paths, written there as
// campaign JSON so that their campaign.json stays byte-stable; a test checks that the two agree.
#pragma once

#include <string>
#include <vector>

#include "tetherplan/control/waypoint.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/polyline.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::campaign {

struct PaperPath {
  std::string name;  // "path1", "path2"
  std::string description;
  model::Polyline corners;                 // reel frame
  std::vector<int> paper_waypoint_counts;  // at the paper's five intervals
};

// The paper's five waypoint intervals, dense to sparse (m, horizontal projection).
const std::vector<double>& PaperIntervals();
const std::vector<PaperPath>& PaperPaths();

struct Experiment {
  int path = 0;  // index into PaperPaths()
  control::ControllerKind controller = control::ControllerKind::kPosition;
  double interval_m = 0.0;
  bool in_paper = true;  // false for the runs the paper did not fly (velocity on path 2, composite)
};

// Path 1 with both primitives, path 2 with position control (the paper's two sets), then velocity
// control on path 2 (the singular case the paper describes) and the composite on both paths.
std::vector<Experiment> PaperExperiments();

struct SuiteMission {
  std::string name;
  std::string description;
  model::Polyline corners;
  planner::Scene scene;
  planner::PlanningMode planning = planner::PlanningMode::kAuto;
};

struct SuitePlant {
  std::string name;
  std::string description;
  model::PlantParams params;
};

// The paper's two paths (path 2 flown over the reel, as the paper flew it) and six of ours.
const std::vector<SuiteMission>& OptimizerMissions();
// The default plant and three plants off it by up to 30 % per field.
// The judging plants, derived from `nominal` (the first is `nominal` itself).
std::vector<SuitePlant> OptimizerPlants(const model::PlantParams& nominal = model::PlantParams{});

// Issue 9's box across the path, a low box that only the tether can touch, a pillar, and a slot
// between two boxes narrower than the tracking error (0.6 m for a 0.4 m UAV).
const std::vector<SuiteMission>& SafetyMissions();

// The judging plants: the default, the optimiser suite's three plants off it, and eight plants
// drawn within +-30 % per field (model::PlantBand) on a seed of their own, apart from the band the
// planner verified over.
std::vector<SuitePlant> SafetyPlants(const model::PlantParams& nominal = model::PlantParams{});

// A mission as the suites plan it: its corners, name, scene and planning mode, the seed, and no
// prediction flights (the suites fly their own); spacing, controller and safety trials are the
// caller's.
planner::PlanRequest MissionRequest(const SuiteMission& m, std::uint64_t seed);

}  // namespace tetherplan::campaign
