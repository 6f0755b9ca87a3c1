#include "tetherplan/planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "text_util.hpp"

#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/contact_chain.hpp"
#include "tetherplan/planner/contact_plan.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/planner/motion_validity.hpp"
#include "tetherplan/planner/safety_verification.hpp"

namespace tetherplan::planner {

std::string PlanRequest::Validate() const {
  std::ostringstream os;
  if (!(std::isfinite(smoothness_weight_m_per_deg) && smoothness_weight_m_per_deg > 0.0 &&
        smoothness_weight_m_per_deg <= kMaxSmoothnessWeightMPerDeg))
    os << "--smoothness-weight " << smoothness_weight_m_per_deg << " m/deg must be within (0, "
       << kMaxSmoothnessWeightMPerDeg << "]";
  else if (!(acceptance_radius_m > 0.0 && acceptance_radius_m <= 10.0))
    os << "acceptance radius " << acceptance_radius_m << " m must be within (0, 10]";
  else if (!(speed_mps > 0.0 && speed_mps <= 10.0))
    os << "speed " << speed_mps << " m/s must be within (0, 10]";
  else if (prediction_trials < 0 || prediction_trials > 1000)
    os << "prediction_trials " << prediction_trials << " must be within [0, 1000]";
  for (double w : pareto_weights)
    if (os.tellp() == 0 && !(std::isfinite(w) && w > 0.0 && w <= kMaxSmoothnessWeightMPerDeg))
      os << "Pareto weight " << w << " m/deg must be within (0, " << kMaxSmoothnessWeightMPerDeg << "]";
  if (os.tellp() != 0) return os.str();
  std::string why = detour.Validate();
  if (why.empty() && spacing.kind == SpacingSpec::Kind::kOptimized) why = optimizer.Validate();
  if (why.empty()) why = safety.Validate();
  if (why.empty()) why = optimizer.band.Validate();
  if (why.empty()) why = plant.Validate();
  return why;
}

void AssignModes(control::ControllerKind controller, const control::SingularityGuard& guard,
                 control::WaypointList& waypoints) {
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    control::Primitive mode = control::Primitive::kVelocity;
    if (controller == control::ControllerKind::kPosition) {
      mode = control::Primitive::kPosition;
    } else if (controller == control::ControllerKind::kComposite && i > 0) {
      // A leg that comes within the guard's exit thresholds is a position-control leg.
      if (control::LegNearApex(waypoints[i - 1].position, waypoints[i].position, guard))
        mode = control::Primitive::kPosition;
    }
    waypoints[i].mode = mode;
  }
  if (!waypoints.empty() && waypoints.size() > 1) waypoints[0].mode = waypoints[1].mode;
}

Prediction Predict(const Plan& plan, const model::PlantParams& plant, const control::FlightOptions& flight, int trials,
                   std::uint64_t seed) {
  Prediction p;
  if (trials <= 0) return p;
  FlightBatch batch;
  // A plan with tether contacts needs its scene's edges to fly, and is judged as it flies.
  const Scene* scene = HasContacts(plan.waypoints) && plan.has_scene ? &plan.scene : nullptr;
  batch.plans.push_back({&plan.waypoints, plan.controller, &plan.reference, plan.smoothness_weight_m_per_deg, scene});
  batch.plants = {plant};
  batch.told = plant;
  batch.options = flight;
  batch.flights = TrialsOverBand(0, 1, trials, seed, 1000);
  const std::vector<control::TrialMetrics> metrics = MetricsOf(FlyBatch(batch));
  const control::AggregateMetrics a = control::Aggregate(metrics);
  p.cross_track_error_m = a.cross_track_error_mean_m;
  p.angular_difference_deg = a.angular_difference_mean_deg;
  p.objective = a.objective;
  p.trials = trials;
  return p;
}

using internal::Coordinates;

OptimizerRequest OptimizerRequestOf(const PlanRequest& request, const model::Polyline& reference) {
  OptimizerRequest r;
  r.reference = reference;
  r.scene = request.scene;
  r.controller = request.controller;
  r.plant = request.plant;
  r.flight = request.flight;
  r.options = request.optimizer;
  r.smoothness_weight_m_per_deg = request.smoothness_weight_m_per_deg;
  r.speed_mps = request.speed_mps;
  r.acceptance_radius_m = request.acceptance_radius_m;
  r.seed = request.seed;
  r.pareto_weights = request.pareto_weights;
  return r;
}

void CheckPlanWithinLimits(const Plan& plan, const Scene& scene, const model::PlantParams& plant,
                           const std::string& source) {
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const model::Vec3& p = plan.waypoints[i].position;
    const std::string where = source + ": waypoints[" + std::to_string(i) + "] " + Coordinates(p) + ": ";
    // A waypoint with contacts: its limits about its virtual reel, the whole chain's length.
    const auto& chain = plan.waypoints[i].contacts;
    if (auto v = chain.empty() ? CheckPoint(scene, p, false) : CheckPointOnChain(scene, p, chain))
      throw Error(ErrorKind::kInfeasible, where + v->message);
    const control::ChainReel end = control::ReelOf(chain);
    const double length = end.wrapped_m + (p - end.reel).norm();
    std::ostringstream os;
    os.precision(4);
    if (length > plant.max_length_m)
      os << "waypoint needs tether length " << length << " m > the plant's max_length_m " << plant.max_length_m << " m";
    else if (length < plant.min_length_m)
      os << "waypoint needs tether length " << length << " m < the plant's min_length_m " << plant.min_length_m << " m";
    if (os.tellp() != 0) throw Error(ErrorKind::kInfeasible, where + os.str());
  }
}


// The waypoints on a reference: the optimiser's choice, or uniform spacing and the paper's modes.
PlanResult SpaceReference(const PlanRequest& request, const Reference& ref) {
  PlanResult result;
  Plan& plan = result.plan;
  plan.detours = ref.detours;
  plan.controller = request.controller;
  plan.has_scene = true;
  plan.scene = request.scene;
  plan.reference = ref.points;
  plan.spacing = request.spacing;
  plan.smoothness_weight_m_per_deg = request.smoothness_weight_m_per_deg;
  plan.planning = request.planning;
  plan.seed = request.seed;
  if (request.spacing.kind == SpacingSpec::Kind::kOptimized) {
    OptimizedPlan optimized = OptimizeReference(OptimizerRequestOf(request, ref.points));
    plan.waypoints = std::move(optimized.waypoints);
    plan.selected = optimized.selected;
    plan.legs = std::move(optimized.legs);
    plan.predicted = optimized.predicted;
    plan.solver = optimized.solver;
    result.optimizer = std::move(optimized.summary);
    result.pareto = std::move(optimized.pareto);
    if (!result.optimizer.model_note.empty())
      result.warnings.push_back(request.source + ": " + result.optimizer.model_note);
    if (result.optimizer.fell_back) result.warnings.push_back(request.source + ": " + result.optimizer.message);
    return result;
  }
  for (const auto& p : UniformSpacing(ref.points, request.spacing.interval_m)) {
    control::Waypoint w;
    w.position = p;
    w.acceptance_radius_m = request.acceptance_radius_m;
    w.speed_mps = request.speed_mps;
    plan.waypoints.push_back(w);
  }
  AssignModes(request.controller, request.flight.executor.guard, plan.waypoints);
  plan.solver.status = "not_run";
  plan.solver.message = "uniform spacing: no optimisation";
  plan.predicted = Predict(plan, request.plant, request.flight, request.prediction_trials, request.seed);
  return result;
}

namespace {

// Whether the contact graph reaches any corner after the first with the tether wrapped round an
// edge (its shortest chain there has contacts).
bool AnyCornerWrapped(const Scene& scene, const model::Polyline& corners) {
  const ContactGraph graph(scene);
  for (std::size_t i = 1; i < corners.size(); ++i)
    if (!graph.ShortestTo(corners[i]).edge_ids.empty()) return true;
  return false;
}

}  // namespace

PlanResult MakePlan(const PlanRequest& request) {
  const std::string why = request.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, why);
  const std::string scene_why = request.scene.Validate();
  if (!scene_why.empty()) throw Error(ErrorKind::kMalformedInput, "scene: " + scene_why);

  std::vector<std::string> warnings;
  model::Polyline corners = request.path;
  const std::vector<int> dropped = MergeNearDuplicates(corners);
  for (int i : dropped)
    warnings.push_back(request.source + ": waypoint " + std::to_string(i + 1) + " duplicates its neighbour; merged");
  if (corners.size() < 2)
    throw Error(ErrorKind::kMalformedInput,
                request.source + ": need at least 2 distinct waypoints after merging duplicates");

  // Each corner's own limits.  The cone is a limit of the motion, not of a waypoint, when the
  // input is flown as it is (the paper's path 2 crosses the apex).
  const bool planning = request.planning == PlanningMode::kAuto;
  // With contacts allowed, a corner whose only fault is its straight tether gets a chain instead.
  const bool contacts = planning && request.tether_contact == TetherContactMode::kAllow;
  bool blocked_tether = false;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (auto v = CheckPoint(request.scene, corners[i], planning)) {
      if (contacts && v->kind == Violation::Kind::kTether) {
        blocked_tether = true;
        continue;
      }
      // The straight tether blocked where contacts are not allowed: say how to allow them.
      const bool hint = planning && v->kind == Violation::Kind::kTether;
      throw Error(ErrorKind::kInfeasible, request.source + ": waypoint " + std::to_string(i + 1) + " " +
                                              Coordinates(corners[i]) + ": " + v->message +
                                              (hint ? " (--tether-contact allow bends it round the obstacles' edges)"
                                                    : ""));
    }
  }
  if (blocked_tether) {
    PlanResult result = PlanWithContacts(request, corners);
    warnings.insert(warnings.end(), result.warnings.begin(), result.warnings.end());
    result.warnings = std::move(warnings);
    return result;
  }
  const std::size_t legs = corners.size() - 1;
  ReferenceRequest reference;
  reference.corners = std::move(corners);
  reference.source = request.source;
  reference.scene = request.scene;
  reference.planning = planning;
  reference.detour = request.detour;
  reference.seed = request.seed;
  // The three stages: the reference without margins, the waypoints on it, then the safety
  // verification, which re-plans through the first two with larger margins where flights came close.
  PlanResult result;
  try {
    const Reference ref = BuildReference(reference, std::vector<double>(legs, 0.0));
    result = VerifySafety(request, reference, ref, SpaceReference(request, ref));
  } catch (const Error& straight) {
    // With contacts allowed, a path whose corners the straight tether reaches but no straight plan
    // flies (a motion that sweeps the tether through an obstacle, and no detour round it) may
    // still be flown with the tether wrapped round an edge, where the contact graph reaches a
    // corner that way (its contact solids, the pillars' prisms, are what the tether wraps round
    // in flight and a little wider than the obstacles the straight tether clears).  When that
    // finds no way either, the straight plan's refusal stands, with the contacts' after it.
    if (!contacts || straight.kind() != ErrorKind::kNoPlan || !AnyCornerWrapped(request.scene, reference.corners))
      throw;
    try {
      result = PlanWithContacts(request, reference.corners);
    } catch (const Error& wrapped) {
      if (wrapped.kind() != ErrorKind::kNoPlan && wrapped.kind() != ErrorKind::kInfeasible) throw;
      std::string wrapped_why = wrapped.what();
      if (wrapped_why.rfind(request.source + ": ", 0) == 0) wrapped_why = wrapped_why.substr(request.source.size() + 2);
      throw Error(ErrorKind::kNoPlan,
                  std::string(straight.what()) + "; with the tether wrapped round the obstacles: " + wrapped_why);
    }
  }
  // The warnings in order: merging, then the stages'.
  warnings.insert(warnings.end(), result.warnings.begin(), result.warnings.end());
  result.warnings = std::move(warnings);
  return result;
}

}  // namespace tetherplan::planner
