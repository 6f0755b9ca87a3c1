// How much of a cluttered space a straight tether lets `plan` reach (issue 22 asks for this
// measurement first): random goals round the reel, and for each whether
//   - a straight tether to it is clear at all (CheckPoint: the UAV's sphere, the height, the
//     length and the tether from the reel; the goal set already excludes the singular cone);
//   - `plan` reaches it from a fixed start (MakePlan, `--planning auto`: the straight leg or an OMPL
//     detour, the tether straight throughout; uniform spacing, no safety flights: the geometry
//     alone is asked);
//   - a free-flying UAV reaches it with the same length limit: OMPL's RRTConnect in R^3, its states
//     the UAV sphere clear of every obstacle, above the height limit and within max_length of the
//     reel (the tether ignored), from the same start;
//   - a tether bent round the obstacles' edges reaches it: planner::ContactGraph finds a clear
//     chain of contacts within max_length whose last segment is outside the cone above its last
//     contact (the geometry only);
//   - `plan --tether-contact allow` reaches it (MakePlan: the contact reference with its via
//     points and detours about each virtual reel, uniform spacing, no safety flights unless
//     --safety-trials asks for them; where the straight tether is clear at the goal, the straight
//     plan, else the tether wrapped round an edge on the way), and how long that plan took at most.
// The free-flying UAV is what issue 22 measures a planner with tether contacts against (>= 95 %).
// A second table compares them like for like on the goals behind obstacles: a plan's flights need
// room for the localiser's drift, so the free-flying UAV is also held 0.5 m and 0.8 m clear of the
// obstacles, against the contact plans whose way round keeps as much (its margin): what the tether
// costs, apart from what the drift costs any UAV that localises as this one does.
//
// Usage: tetherplan_reachability [--goals N] [--seed S] [--scene FILE.json]... [--held-out K] [--crowded 0|1]
//        [--write DIR] [--safety-trials N] [--dynamic 0|1] [--plant FILE.json]
// (default: 100 goals per scene, seed 1, data/scenes/cluttered.json, one generated scene and one
// generated with 20 obstacles).  --write DIR: each scene as DIR/scene_K.json and its goals behind
// the obstacles as DIR/goals_K.csv (x,y,z), so that any plan timed here can be made again as a
// command: `tetherplan plan` of the start and the goal, `--scene DIR/scene_K.json --tether-contact allow`.
// --safety-trials N: each contact plan verified as `plan` verifies it (N flights over the plant
// band, judged with the wrapped tether; `plan`'s default is 200), so that the reach counted is
// what `plan` writes and the times are `plan`'s own; --dynamic 1: planned and verified for the
// dynamic plant (`plan --plant data/plants/dynamic.json`); --plant FILE: for that plant (`plan
// --plant FILE`; it replaces --dynamic; benchmarks/plants/ has the plants with less localiser drift that
// docs/planner.md measures the reach with).  The straight plans stay unverified.
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/file_output.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/contact_chain.hpp"
#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/scene.hpp"

#include "scene_draws.hpp"

namespace tp = tetherplan;
namespace ob = ompl::base;
namespace og = ompl::geometric;
using tp::model::Vec3;

namespace {

using scene_draws::DrawGoals;
using scene_draws::GeneratedScene;
using scene_draws::kStart;

// The clearances beyond the UAV's radius a plan's flights need from the obstacles, for the
// like-for-like reach (below): 0.5 m is the least any written contact plan's way keeps (the
// localiser's drift, 0.14 m per axis, reaches 0.4-0.8 m in a flight's tail), 0.8 m the most the
// contact planner asks for (ContactReferenceOptions::margins_m).
constexpr double kMarginsM[] = {0.5, 0.8};
constexpr int kMargins = 2;

// A free-flying UAV, the same length limit (its distance from the reel), the tether ignored.
// With margin_m > 0 it keeps its sphere that much further from every obstacle, relieved near the
// start and the goal as `plan` relieves a leg's ends (TrackingMargin: what keeps the end valid, less
// 5 cm, plus half the distance from it), so that a goal near an obstacle stays reachable.
bool UntetheredReaches(const tp::planner::Scene& scene, const Vec3& goal, double time_limit_s, double margin_m = 0.0) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  const double r = scene.max_length_m;
  bounds.setLow(0, -r);
  bounds.setHigh(0, r);
  bounds.setLow(1, 0.0);
  bounds.setHigh(1, r);
  bounds.setLow(2, -r);
  bounds.setHigh(2, r);
  space->setBounds(bounds);
  auto relief = [&](const Vec3& end) {
    double room = margin_m;
    for (const auto& o : scene.obstacles) room = std::min(room, o.Distance(end) - scene.uav_radius_m - 0.05);
    return std::max(0.0, room);
  };
  tp::planner::TrackingMargin margin;
  margin.margin_m = margin_m;
  margin.reliefs = {{kStart, relief(kStart)}, {goal, relief(goal)}};
  og::SimpleSetup setup(space);
  setup.setStateValidityChecker([&](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    const Vec3 p(v->values[0], v->values[1], v->values[2]);
    if (p.norm() > scene.max_length_m || p.y() < scene.min_height_m + scene.uav_radius_m) return false;
    const double keep = scene.uav_radius_m + (margin_m > 0.0 ? margin.At(p) : 0.0);
    for (const auto& o : scene.obstacles)
      if (o.Distance(p) < keep) return false;
    return true;
  });
  // Motions checked every 2 cm: thinner than any obstacle here.
  setup.getSpaceInformation()->setStateValidityCheckingResolution(0.02 / space->getMaximumExtent());
  ob::ScopedState<> start(space), target(space);
  for (int i = 0; i < 3; ++i) {
    start[i] = kStart[i];
    target[i] = goal[i];
  }
  setup.setStartAndGoalStates(start, target);
  setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
  return setup.solve(time_limit_s) == ob::PlannerStatus::EXACT_SOLUTION;
}

// --safety-trials, --dynamic: the contact plans' verification flights and the plant they are for.
int safety_trials = 0;
tp::model::PlantParams plant;

// `plan` from the start to the goal, the tether straight: the straight leg or an OMPL detour.
// A contact plan's margin: the least its way keeps from the obstacles (its safety record's).
bool PlanReaches(const tp::planner::Scene& scene, const Vec3& goal, std::uint64_t seed, std::string* why,
                 tp::planner::TetherContactMode contacts = tp::planner::TetherContactMode::kForbid,
                 double* margin_m = nullptr) {
  tp::planner::PlanRequest r;
  r.tether_contact = contacts;
  r.path = {kStart, goal};
  r.scene = scene;
  r.spacing.kind = tp::planner::SpacingSpec::Kind::kUniform;
  r.spacing.interval_m = 0.5;
  r.planning = tp::planner::PlanningMode::kAuto;
  r.safety.trials = contacts == tp::planner::TetherContactMode::kAllow ? safety_trials : 0;
  r.plant = plant;
  r.prediction_trials = 0;
  r.seed = seed;
  try {
    const tp::planner::Plan plan = tp::planner::MakePlan(r).plan;
    if (margin_m) *margin_m = plan.safety.legs.empty() ? 0.0 : plan.safety.legs.front().margin_m;
    return true;
  } catch (const tp::Error& e) {
    *why = e.what();
    return false;
  }
}

// Behind the obstacles (the goals whose straight tether is not clear), like for like: a free-flying
// UAV keeping each margin against the contact plans whose way keeps at least it.
struct BehindObstacles {
  std::string scene;
  int goals = 0, free = 0, planned = 0;
  int free_at[kMargins] = {}, planned_at[kMargins] = {};
  std::vector<double> plan_s;  // each contact plan's time, `plan --tether-contact allow` (its flights: --safety-trials)
};

// --write DIR: the scenes measured and their goals behind the obstacles, numbered in order.
std::string write_dir;
int scenes_written = 0;

BehindObstacles Measure(const std::string& name, const tp::planner::Scene& scene, int n, std::uint64_t seed) {
  BehindObstacles behind;
  std::string goals_csv = "x,y,z\n";
  behind.scene = name;
  const auto begin = std::chrono::steady_clock::now();
  const std::vector<Vec3> goals = DrawGoals(scene, n, seed);
  const tp::planner::ContactGraph graph(scene);
  const double graph_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  int straight_clear = 0, planned = 0, untethered = 0, planned_not_untethered = 0, chained = 0, most_contacts = 0;
  int allowed = 0, allowed_refused_shown = 0;
  double slowest_allow_s = 0.0;
  for (int k = 0; k < n; ++k) {
    const Vec3& g = goals[static_cast<std::size_t>(k)];
    const bool clear = !tp::planner::CheckPoint(scene, g).has_value();
    std::string why;
    const bool plan = clear && PlanReaches(scene, g, tp::model::DeriveSeed(seed, static_cast<std::uint64_t>(k)), &why);
    const bool free = UntetheredReaches(scene, g, 0.5);
    const tp::planner::ContactGraph::Chain chain = graph.ShortestTo(g);
    if (!chain.found && static_cast<int>(k) - chained < 3)
      std::fprintf(stderr, "%s: goal (%.2f, %.2f, %.2f) has no chain of contacts: %s\n", name.c_str(), g.x(), g.y(),
                   g.z(), chain.why.c_str());
    chained += chain.found;
    if (chain.found) most_contacts = std::max(most_contacts, static_cast<int>(chain.edges.size()));
    // The few goals whose straight tether is clear and `plan` still refuses, on stderr: why.
    if (clear && !plan && straight_clear - planned < 3)
      std::fprintf(stderr, "%s: goal (%.2f, %.2f, %.2f) refused: %s\n", name.c_str(), g.x(), g.y(), g.z(), why.c_str());
    // With contacts allowed: the same as `plan` where `plan` reaches the goal with the tether
    // straight; elsewhere `plan --tether-contact allow` (behind an obstacle a chain of contacts;
    // with the straight tether clear at the goal but no straight way there, the tether may wrap
    // round an edge on the way and stay wrapped at the goal).
    const auto allow_begin = std::chrono::steady_clock::now();
    std::string allow_why;
    double way_margin_m = 0.0;
    const bool allow = plan || PlanReaches(scene, g, tp::model::DeriveSeed(seed, static_cast<std::uint64_t>(k)),
                                           &allow_why, tp::planner::TetherContactMode::kAllow, &way_margin_m);
    if (!clear) {
      const double allow_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - allow_begin).count();
      slowest_allow_s = std::max(slowest_allow_s, allow_s);
      behind.plan_s.push_back(allow_s);
    }
    if (free && !allow && allowed_refused_shown++ < 3)
      std::fprintf(stderr, "%s: goal (%.2f, %.2f, %.2f) refused with contacts allowed: %s\n", name.c_str(), g.x(),
                   g.y(), g.z(), allow_why.c_str());
    if (!clear) {
      char line[96];
      std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", g.x(), g.y(), g.z());
      goals_csv += line;
      ++behind.goals;
      behind.free += free;
      behind.planned += allow;
      for (int m = 0; m < kMargins; ++m) {
        behind.free_at[m] += free && UntetheredReaches(scene, g, 0.5, kMarginsM[m]);
        behind.planned_at[m] += allow && way_margin_m >= kMarginsM[m] - 1e-9;
      }
    }
    allowed += allow;
    straight_clear += clear;
    planned += plan;
    untethered += free;
    planned_not_untethered += plan && !free;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  if (!write_dir.empty()) {
    const std::string k = std::to_string(scenes_written++);
    tp::model::WriteFileAtomically(write_dir + "/scene_" + k + ".json", tp::planner::SceneToJson(scene));
    tp::model::WriteFileAtomically(write_dir + "/goals_" + k + ".csv", goals_csv);
    std::fprintf(stderr, "%s: written as %s/scene_%s.json, its goals behind obstacles %s/goals_%s.csv\n", name.c_str(),
                 write_dir.c_str(), k.c_str(), write_dir.c_str(), k.c_str());
  }
  std::printf("| %s | %zu | %d | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %d | %.1f %% (%.1f %%, up to %d contacts) | "
              "%.1f %% (%.1f %%), slowest %.2f s | %zu points, %.2f s | %.0f s |\n",
              name.c_str(), scene.obstacles.size(), n, 100.0 * straight_clear / n, 100.0 * planned / n,
              100.0 * untethered / n, untethered > 0 ? 100.0 * planned / untethered : 0.0, planned_not_untethered,
              100.0 * chained / n, untethered > 0 ? 100.0 * chained / untethered : 0.0, most_contacts,
              100.0 * allowed / n, untethered > 0 ? 100.0 * allowed / untethered : 0.0, slowest_allow_s, graph.points(),
              graph_s, seconds);
  std::fflush(stdout);
  return behind;
}

}  // namespace

int main(int argc, char** argv) {
  int goals = 100, held_out = 1;
  bool crowded = true;
  std::uint64_t seed = 1;
  std::vector<std::string> scene_files;
  std::string plant_file;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--goals")) goals = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--scene")) scene_files.push_back(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--held-out")) held_out = std::max(0, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--crowded")) crowded = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--write"))
      write_dir = argv[i + 1];
    else if (!std::strcmp(argv[i], "--safety-trials"))
      safety_trials = std::max(0, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--dynamic") && std::atoi(argv[i + 1]) != 0)
      plant.model = tp::model::PlantModel::kDynamic;
    else if (!std::strcmp(argv[i], "--plant"))
      plant_file = argv[i + 1];
  }
  if (!plant_file.empty()) {
    try {
      plant = tp::model::ParsePlantParamsJson(tp::planner::ReadTextFile(plant_file, 1u << 20), plant_file);
    } catch (const tp::Error& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return 2;
    }
  }
  if (scene_files.empty()) scene_files.push_back(std::string(TETHERPLAN_SOURCE_DIR) + "/data/scenes/cluttered.json");
  tp::planner::ConfigureOmpl(seed);
  if (safety_trials > 0)
    std::printf("Contact plans verified by %d flights each over the %s plant's band%s%s, as `plan` verifies them.\n\n",
                safety_trials, plant.model == tp::model::PlantModel::kDynamic ? "dynamic" : "kinematic",
                plant_file.empty() ? "" : ", the plant ", plant_file.c_str());
  std::printf(
      "| scene | obstacles | goals | straight tether clear at the goal | `plan` reaches | a free-flying UAV "
      "reaches | `plan` / free-flying | `plan` only | a chain of contacts reaches (of free-flying) | "
      "`plan --tether-contact allow` reaches (of free-flying) | its graph | time |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<BehindObstacles> behind;
  for (const std::string& file : scene_files) {
    const tp::planner::Scene scene = tp::planner::ParseSceneJson(tp::planner::ReadTextFile(file, 1u << 20), file);
    behind.push_back(Measure(file.substr(file.find_last_of('/') + 1), scene, goals, seed));
  }
  for (int k = 0; k < held_out; ++k)
    behind.push_back(Measure("generated " + std::to_string(k),
                             GeneratedScene(tp::model::DeriveSeed(0x7265616368, k), 6.0), goals, seed));
  // Issue 22's time target is on 20 obstacles.
  if (crowded)
    behind.push_back(Measure("generated, 20 obstacles",
                             GeneratedScene(tp::model::DeriveSeed(0x7265616368, 99), 6.0, 20), goals, seed));
  // A flight needs room for its drift: the free-flying UAV held to the same clearance as the
  // contact plans' ways (geometry only, no flights on either side).
  std::printf("\n| scene | goals behind obstacles | free-flying UAV | `plan --tether-contact allow` (of free-flying)");
  for (double m : kMarginsM)
    std::printf(" | free-flying, %.1f m clear | contact plans whose way keeps %.1f m (of free-flying)", m, m);
  std::printf(" | contact plan time: median, 90th percentile, slowest |\n|---|---|---|---|");
  for (int m = 0; m < kMargins; ++m) std::printf("---|---|");
  std::printf("---|");
  std::printf("\n");
  auto percent = [](int a, int b) { return b > 0 ? 100.0 * a / b : 0.0; };
  for (const BehindObstacles& b : behind) {
    std::printf("| %s | %d | %d | %d (%.1f %%)", b.scene.c_str(), b.goals, b.free, b.planned,
                percent(b.planned, b.free));
    for (int m = 0; m < kMargins; ++m)
      std::printf(" | %d | %d (%.1f %%)", b.free_at[m], b.planned_at[m], percent(b.planned_at[m], b.free_at[m]));
    std::vector<double> t = b.plan_s;
    std::sort(t.begin(), t.end());
    auto at = [&](double q) {
      return t.empty() ? 0.0 : t[std::min(t.size() - 1, static_cast<std::size_t>(q * static_cast<double>(t.size())))];
    };
    std::printf(" | %.2f, %.2f, %.2f s |\n", at(0.5), at(0.9), t.empty() ? 0.0 : t.back());
  }
  return 0;
}
