// Detours with OMPL in tether coordinates: a path between two valid points that keeps out of the
// singular cone, above min_height, within the tether limits, and clear of every obstacle with the
// UAV and with its tether.  docs/planner.md has the design.
#pragma once

#include <cstdint>
#include <string>

#include "tetherplan/model/polyline.hpp"
#include "tetherplan/planner/scene.hpp"

namespace tetherplan::planner {

enum class PlannerKind { kRRTConnect, kRRTstar, kBITstar, kPRMstar };
const char* ToString(PlannerKind k);
bool ParsePlannerKind(const std::string& text, PlannerKind* out);

struct DetourOptions {
  PlannerKind planner = PlannerKind::kRRTConnect;
  // RRTConnect's budget: iterations of its loop per detour, shared by its attempts.  This, not the
  // clock, ends a search that finds nothing, so the same query and seed give the same detour on
  // any machine and under any load (before, a 1 s clock did, and a loaded host refused plans an
  // idle one wrote: docs/planner.md, "Determinism and logging").
  unsigned iterations = kDefaultIterations;
  static constexpr unsigned kDefaultIterations = 200000;
  // A guard on the wall clock: a detour still searching when it runs out stops there
  // (DetourResult::clock_stopped), and what it returns then depends on the machine's speed.  Far
  // above what the iteration budget takes here (docs/planner.md), so that it does not bind.
  double time_limit_s = 10.0;
  // The asymptotically optimal planners also stop after this many iterations once they have a
  // solution, so that a fixed seed gives the same path whatever the machine's speed.
  unsigned optimizing_iterations = 3000;
  bool simplify = true;
  // RRTConnect queries per detour, each on its own seed; the shortest is kept (PlanDetour).
  int attempts = 5;
  // OMPL samples tether lengths up to max(L_start, L_goal) * factor + 0.5 m (within the scene's
  // limits), so a detour stays in the neighbourhood of its leg instead of exploring 45 m of sky.
  double length_region_factor = 1.5;
  double recheck_step_m = 0.01;
  // Seeds this query's own random generators (sampler, planner, simplifier): the same query and
  // seed give the same detour whatever was planned before it in the process.  MakePlan derives
  // one per leg and attempt from its request's seed.
  std::uint64_t seed = 0;

  std::string Validate() const;
};

enum class DetourStatus {
  kFound,
  kInvalidStart,  // the start breaks a limit: no plan can start there
  kInvalidGoal,
  kTimeout,        // no solution within the iteration budget (or the clock's guard)
  kApproximate,    // OMPL returned an approximate solution: it does not reach the goal, a failure
  kRecheckFailed,  // the final path failed the dense re-check (never written)
};
const char* ToString(DetourStatus s);

struct DetourResult {
  DetourStatus status = DetourStatus::kTimeout;
  model::Polyline path;  // start ... goal, for kFound
  double time_s = 0.0;   // planning + simplification wall time
  unsigned iterations = 0;     // RRTConnect's iterations over every attempt (the budget's use)
  bool clock_stopped = false;  // the time limit, not the iterations, ended the search
  std::string message;
};

// Routes OMPL's log to stderr (warnings and errors only) and seeds OMPL's process-wide generator.
// The detours do not depend on it (each query seeds its own generators, DetourOptions::seed)
// except BIT*'s, whose implicit graph draws from that generator with no way to seed it; OMPL
// accepts the seed only before its first random number in the process, so the CLI calls this
// first thing.  Returns false when the seed came too late to take effect.
bool ConfigureOmpl(std::uint64_t seed);

// Plans a detour from start to goal.  Never throws for a planning failure (see the status).
DetourResult PlanDetour(const Scene& scene, const Vec3& start, const Vec3& goal, const DetourOptions& options);

}  // namespace tetherplan::planner
