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
//     points and detours about each virtual reel, uniform spacing, no safety flights), and how
//     long that plan took at most.
// The free-flying UAV is what issue 22 measures a planner with tether contacts against (>= 95 %).
//
// Usage: tetherplan_reachability [--goals N] [--seed S] [--scene FILE.json]... [--held-out K] [--crowded 0|1]
// (default: 100 goals per scene, seed 1, data/scenes/cluttered.json, one generated scene and one
// generated with 20 obstacles).
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "tetherplan/model/error.hpp"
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

// A free-flying UAV, the same length limit (its distance from the reel), the tether ignored.
bool UntetheredReaches(const tp::planner::Scene& scene, const Vec3& goal, double time_limit_s) {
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
  og::SimpleSetup setup(space);
  setup.setStateValidityChecker([&](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    const Vec3 p(v->values[0], v->values[1], v->values[2]);
    if (p.norm() > scene.max_length_m || p.y() < scene.min_height_m + scene.uav_radius_m) return false;
    for (const auto& o : scene.obstacles)
      if (o.Distance(p) < scene.uav_radius_m) return false;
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

// `plan` from the start to the goal, the tether straight: the straight leg or an OMPL detour.
bool PlanReaches(const tp::planner::Scene& scene, const Vec3& goal, std::uint64_t seed, std::string* why,
                 tp::planner::TetherContactMode contacts = tp::planner::TetherContactMode::kForbid) {
  tp::planner::PlanRequest r;
  r.tether_contact = contacts;
  r.path = {kStart, goal};
  r.scene = scene;
  r.spacing.kind = tp::planner::SpacingSpec::Kind::kUniform;
  r.spacing.interval_m = 0.5;
  r.planning = tp::planner::PlanningMode::kAuto;
  r.safety.trials = 0;
  r.prediction_trials = 0;
  r.seed = seed;
  try {
    tp::planner::MakePlan(r);
    return true;
  } catch (const tp::Error& e) {
    *why = e.what();
    return false;
  }
}

void Measure(const std::string& name, const tp::planner::Scene& scene, int n, std::uint64_t seed) {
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
    // With contacts allowed: the same as `plan` where the straight tether is clear.
    const auto allow_begin = std::chrono::steady_clock::now();
    std::string allow_why;
    const bool allow = plan || (!clear && PlanReaches(scene, g, tp::model::DeriveSeed(seed, static_cast<std::uint64_t>(k)),
                                                      &allow_why, tp::planner::TetherContactMode::kAllow));
    if (!clear)
      slowest_allow_s = std::max(slowest_allow_s, std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                                                allow_begin).count());
    if (free && !allow && allowed_refused_shown++ < 3)
      std::fprintf(stderr, "%s: goal (%.2f, %.2f, %.2f) refused with contacts allowed: %s\n", name.c_str(), g.x(),
                   g.y(), g.z(), (clear ? why : allow_why).c_str());
    allowed += allow;
    straight_clear += clear;
    planned += plan;
    untethered += free;
    planned_not_untethered += plan && !free;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::printf("| %s | %zu | %d | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %d | %.1f %% (%.1f %%, up to %d contacts) | "
              "%.1f %% (%.1f %%), slowest %.2f s | %zu points, %.2f s | %.0f s |\n",
              name.c_str(), scene.obstacles.size(), n, 100.0 * straight_clear / n, 100.0 * planned / n,
              100.0 * untethered / n, untethered > 0 ? 100.0 * planned / untethered : 0.0, planned_not_untethered,
              100.0 * chained / n, untethered > 0 ? 100.0 * chained / untethered : 0.0, most_contacts,
              100.0 * allowed / n, untethered > 0 ? 100.0 * allowed / untethered : 0.0, slowest_allow_s, graph.points(),
              graph_s, seconds);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int goals = 100, held_out = 1;
  bool crowded = true;
  std::uint64_t seed = 1;
  std::vector<std::string> scene_files;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--goals")) goals = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--scene")) scene_files.push_back(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--held-out")) held_out = std::max(0, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--crowded")) crowded = std::atoi(argv[i + 1]) != 0;
  }
  if (scene_files.empty()) scene_files.push_back(std::string(TETHERPLAN_SOURCE_DIR) + "/data/scenes/cluttered.json");
  tp::planner::ConfigureOmpl(seed);
  std::printf(
      "| scene | obstacles | goals | straight tether clear at the goal | `plan` reaches | a free-flying UAV "
      "reaches | `plan` / free-flying | `plan` only | a chain of contacts reaches (of free-flying) | "
      "`plan --tether-contact allow` reaches (of free-flying) | its graph | time |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& file : scene_files) {
    const tp::planner::Scene scene = tp::planner::ParseSceneJson(tp::planner::ReadTextFile(file, 1u << 20), file);
    Measure(file.substr(file.find_last_of('/') + 1), scene, goals, seed);
  }
  for (int k = 0; k < held_out; ++k)
    Measure("generated " + std::to_string(k), GeneratedScene(tp::model::DeriveSeed(0x7265616368, k), 6.0), goals,
            seed);
  // Issue 22's time target is on 20 obstacles.
  if (crowded) Measure("generated, 20 obstacles", GeneratedScene(tp::model::DeriveSeed(0x7265616368, 99), 6.0, 20), goals, seed);
  return 0;
}
