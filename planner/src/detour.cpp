#include "tetherplan/planner/detour.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ompl_tether_space.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/motion_validity.hpp"

namespace tetherplan::planner {

const char* ToString(PlannerKind k) {
  switch (k) {
    case PlannerKind::kRRTConnect:
      return "rrtconnect";
    case PlannerKind::kRRTstar:
      return "rrtstar";
    case PlannerKind::kBITstar:
      return "bitstar";
    case PlannerKind::kPRMstar:
      return "prmstar";
  }
  return "rrtconnect";
}

bool ParsePlannerKind(const std::string& text, PlannerKind* out) {
  for (PlannerKind k : {PlannerKind::kRRTConnect, PlannerKind::kRRTstar, PlannerKind::kBITstar, PlannerKind::kPRMstar})
    if (text == ToString(k)) {
      *out = k;
      return true;
    }
  return false;
}

const char* ToString(DetourStatus s) {
  switch (s) {
    case DetourStatus::kFound:
      return "found";
    case DetourStatus::kInvalidStart:
      return "invalid_start";
    case DetourStatus::kInvalidGoal:
      return "invalid_goal";
    case DetourStatus::kTimeout:
      return "timeout";
    case DetourStatus::kApproximate:
      return "approximate";
    case DetourStatus::kRecheckFailed:
      return "recheck_failed";
  }
  return "timeout";
}

std::string DetourOptions::Validate() const {
  std::ostringstream os;
  if (!(std::isfinite(time_limit_s) && time_limit_s > 0.0 && time_limit_s <= 600.0))
    os << "planning time limit " << time_limit_s << " s must be within (0, 600]";
  else if (iterations < 1 || iterations > 100000000)
    os << "planning iterations " << iterations << " must be within [1, 100000000]";
  else if (!(std::isfinite(recheck_step_m) && recheck_step_m > 0.0 && recheck_step_m <= 0.1))
    os << "recheck_step_m = " << recheck_step_m << " must be within (0, 0.1]";
  else if (!(std::isfinite(length_region_factor) && length_region_factor >= 1.0))
    os << "length_region_factor = " << length_region_factor << " must be finite and >= 1";
  else if (optimizing_iterations == 0)
    os << "optimizing_iterations must be > 0";
  else if (attempts < 1 || attempts > 100)
    os << "attempts = " << attempts << " must be within [1, 100]";
  return os.str();
}

namespace {

// OMPL's messages go to stderr, never to stdout (where the plan may be written).
class StderrOutputHandler : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char*, int) override {
    if (level >= ompl::msg::LOG_WARN) std::fprintf(stderr, "ompl: %s\n", text.c_str());
  }
};

void RouteOmplLog() {
  // Never destroyed: OMPL keeps the pointer and may log during static destruction at exit.
  static auto* handler = new StderrOutputHandler;
  ompl::msg::useOutputHandler(handler);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

}  // namespace

bool ConfigureOmpl(std::uint64_t seed) {
  RouteOmplLog();
  // OMPL takes a 32-bit seed; 0 is not a usable seed there.
  const auto seed32 = static_cast<std::uint_fast32_t>(model::DeriveSeed(seed, 0x0417) % 0xFFFFFFFBu + 1u);
  ompl::RNG::setSeed(seed32);
  return ompl::RNG::getSeed() == seed32;
}

namespace {

// One query of the planner with its own seed, within `iterations` of RRTConnect's loop (or, for
// the optimizing planners, their own iteration count) and `time_limit_s` of the clock.
DetourResult Attempt(const Scene& scene, const Vec3& start, const Vec3& goal, const DetourOptions& options,
                     unsigned iterations, double time_limit_s) {
  DetourResult result;
  const auto begin = std::chrono::steady_clock::now();
  auto setup = internal::MakeQuerySetup(scene, start, goal, options);
  // An end outside the planner's state space (its bounds) would have OMPL wait for a valid goal
  // sample until the budget ran out: say so at once.
  const auto& si = setup->getSpaceInformation();
  const auto& pdef = setup->getProblemDefinition();
  const bool at_start = !si->isValid(pdef->getStartState(0));
  if (at_start || !si->isValid(pdef->getGoal()->as<ompl::base::GoalState>()->getState())) {
    result.status = at_start ? DetourStatus::kInvalidStart : DetourStatus::kInvalidGoal;
    result.message = std::string("the ") + (at_start ? "start" : "goal") +
                     " is outside the planner's state space (below the reel's horizon or in its cone)";
    return result;
  }

  namespace ob = ompl::base;
  // OMPL evaluates the condition once per iteration of the planner's loop, so an iteration count
  // stops it at the same state whatever the machine's speed; the clock is only a guard.  (The
  // counters must outlive the condition.)
  const bool connect = options.planner == PlannerKind::kRRTConnect;
  ob::IterationTerminationCondition counted(connect ? iterations : options.optimizing_iterations);
  bool clock_stopped = false;
  const auto deadline = begin + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(time_limit_s));
  ob::PlannerTerminationCondition ptc([&] {
    if (counted.eval()) return true;
    return clock_stopped = std::chrono::steady_clock::now() >= deadline;
  });
  ob::PlannerStatus status;
  try {
    status = setup->solve(ptc);
  } catch (const std::exception& e) {
    // OMPL reports misuse by exception; a planning failure is a status here, never a crash.
    result.status = DetourStatus::kTimeout;
    result.message = std::string("the planner failed: ") + e.what();
    return result;
  }
  // The condition is evaluated once more than the iterations the planner ran.
  result.iterations = connect ? std::min(iterations, counted.getTimesCalled()) : 0;
  result.clock_stopped = clock_stopped;
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !setup->haveExactSolutionPath()) {
    result.status =
        status == ob::PlannerStatus::APPROXIMATE_SOLUTION ? DetourStatus::kApproximate : DetourStatus::kTimeout;
    std::ostringstream os;
    os << "no detour found by " << ToString(options.planner);
    if (clock_stopped)
      os << " before the clock's " << time_limit_s << " s (the time limit) stopped it";
    else if (connect)
      os << " in " << iterations << " iterations";
    else
      os << " in " << options.optimizing_iterations << " iterations";
    os << " (" << status.asString() << ")";
    result.message = os.str();
    result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    return result;
  }
  if (options.simplify) {
    internal::SeedSimplifier(*setup, options.seed);  // solve() made an unseeded one
    setup->simplifySolution();
  }
  const auto& path = setup->getSolutionPath();
  for (unsigned i = 0; i < static_cast<unsigned>(path.getStateCount()); ++i)
    result.path.push_back(internal::TetherStateSpace::Position(path.getState(i)));
  // The exact ends, not their round trip through tether coordinates.
  result.path.front() = start;
  result.path.back() = goal;
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  // Simplified and interpolated states were never checked as such: re-check the whole path.
  if (auto failure = DenseRecheck(scene, result.path, options.recheck_step_m)) {
    result.status = DetourStatus::kRecheckFailed;
    std::ostringstream os;
    os << "the detour failed the dense re-check at " << failure->arc_length_m << " m: " << failure->violation.message;
    result.message = os.str();
    result.path.clear();
    return result;
  }
  result.status = DetourStatus::kFound;
  return result;
}

}  // namespace

DetourResult PlanDetour(const Scene& scene, const Vec3& start, const Vec3& goal, const DetourOptions& options) {
  RouteOmplLog();
  DetourResult result;
  if (auto v = CheckPoint(scene, start)) {
    result.status = DetourStatus::kInvalidStart;
    result.message = v->message;
    return result;
  }
  if (auto v = CheckPoint(scene, goal)) {
    result.status = DetourStatus::kInvalidGoal;
    result.message = v->message;
    return result;
  }
  // RRTConnect's first solution is a random one, and its length varies several-fold between seeds
  // (round the box or round the back of the reel); a longer detour is a longer flight, with more
  // localisation drift where it ends.  So it is planned `attempts` times on seeds of its own and
  // the shortest kept.  The optimizing planners refine one tree instead.  All attempts share the
  // iteration budget (and the clock's guard): an attempt that finds nothing in what is left ends
  // the search.
  const auto begin = std::chrono::steady_clock::now();
  const int attempts = options.planner == PlannerKind::kRRTConnect ? options.attempts : 1;
  bool found = false, clock_stopped = false;
  unsigned used = 0;
  for (int k = 0; k < attempts; ++k) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    const double left = options.time_limit_s - elapsed;
    if (k > 0 && (used >= options.iterations || !(left > 0.0))) {
      clock_stopped = clock_stopped || used < options.iterations;
      break;
    }
    DetourOptions attempt = options;
    attempt.seed = k == 0 ? options.seed : model::DeriveSeed(options.seed, 0x617474 + static_cast<std::uint64_t>(k));
    DetourResult r =
        Attempt(scene, start, goal, attempt, options.iterations - used, k == 0 ? options.time_limit_s : left);
    used += r.iterations;
    clock_stopped = clock_stopped || r.clock_stopped;
    if (r.status == DetourStatus::kFound) {
      if (!found || model::ArcLength(r.path) < model::ArcLength(result.path)) result = std::move(r);
      found = true;
    } else if (!found) {
      result = std::move(r);  // the first attempt found nothing in the whole budget
      break;
    }
  }
  result.iterations = used;
  result.clock_stopped = clock_stopped;
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return result;
}

}  // namespace tetherplan::planner
