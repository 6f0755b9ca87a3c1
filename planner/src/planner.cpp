#include "tetherplan/planner/planner.hpp"

#include <cmath>
#include <sstream>

#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "optimizer/optimize.hpp"
#include "tetherplan/planner/motion_validity.hpp"

namespace tetherplan::planner {

const char* ToString(PlanningMode m) { return m == PlanningMode::kAuto ? "auto" : "off"; }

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
  control::FlightOptions options = flight;
  options.executor.controller = plan.controller;
  std::vector<control::TrialMetrics> metrics;
  for (int t = 0; t < trials; ++t) {
    const control::FlightRecord record =
        control::Fly(plan.waypoints, plant, options, model::DeriveSeed(seed, 1000 + t));
    metrics.push_back(control::EvaluateTrial(t, record, plan.reference, plan.smoothness_weight_m_per_deg));
  }
  const control::AggregateMetrics a = control::Aggregate(metrics);
  p.cross_track_error_m = a.cross_track_error_mean_m;
  p.angular_difference_deg = a.angular_difference_mean_deg;
  p.objective = a.objective;
  p.trials = trials;
  return p;
}

namespace {

std::string Coordinates(const model::Vec3& p) {
  std::ostringstream os;
  os.precision(4);
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

}  // namespace

void CheckPlanWithinLimits(const Plan& plan, const Scene& scene, const model::PlantParams& plant,
                           const std::string& source) {
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const model::Vec3& p = plan.waypoints[i].position;
    const std::string where = source + ": waypoints[" + std::to_string(i) + "] " + Coordinates(p) + ": ";
    if (auto v = CheckPoint(scene, p, false)) throw Error(ErrorKind::kInfeasible, where + v->message);
    const double length = p.norm();
    std::ostringstream os;
    os.precision(4);
    if (length > plant.max_length_m)
      os << "waypoint needs tether length " << length << " m > the plant's max_length_m " << plant.max_length_m << " m";
    else if (length < plant.min_length_m)
      os << "waypoint needs tether length " << length << " m < the plant's min_length_m " << plant.min_length_m << " m";
    if (os.tellp() != 0) throw Error(ErrorKind::kInfeasible, where + os.str());
  }
}

PlanResult MakePlan(const PlanRequest& request) {
  const std::string why = request.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, why);
  const std::string scene_why = request.scene.Validate();
  if (!scene_why.empty()) throw Error(ErrorKind::kMalformedInput, "scene: " + scene_why);

  PlanResult result;
  model::Polyline corners = request.path;
  const std::vector<int> dropped = MergeNearDuplicates(corners);
  for (int i : dropped)
    result.warnings.push_back(request.source + ": waypoint " + std::to_string(i + 1) +
                              " duplicates its neighbour; merged");
  if (corners.size() < 2)
    throw Error(ErrorKind::kMalformedInput,
                request.source + ": need at least 2 distinct waypoints after merging duplicates");

  // Each corner's own limits.  The cone is a limit of the motion, not of a waypoint, when the
  // input is flown as it is (the paper's path 2 crosses the apex).
  const bool planning = request.planning == PlanningMode::kAuto;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (auto v = CheckPoint(request.scene, corners[i], planning)) {
      throw Error(ErrorKind::kInfeasible, request.source + ": waypoint " + std::to_string(i + 1) + " " +
                                              Coordinates(corners[i]) + ": " + v->message);
    }
  }
  // Keep each valid straight leg; replace each invalid one by an OMPL detour between its ends.
  Plan& plan = result.plan;
  model::Polyline reference{corners.front()};
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const std::optional<Violation> broken =
        planning ? CheckMotion(request.scene, corners[i - 1], corners[i]) : std::nullopt;
    if (!broken) {
      reference.push_back(corners[i]);
      continue;
    }
    const DetourResult detour = PlanDetour(request.scene, corners[i - 1], corners[i], request.detour);
    const std::string leg = "the leg from waypoint " + std::to_string(i) + " to " + std::to_string(i + 1);
    if (detour.status != DetourStatus::kFound)
      throw Error(ErrorKind::kNoPlan,
                  request.source + ": " + leg + " is not valid (" + broken->message + ") and " + detour.message);
    reference.insert(reference.end(), detour.path.begin() + 1, detour.path.end());
    plan.detours.push_back({static_cast<int>(i), broken->message, ToString(request.detour.planner),
                            static_cast<int>(detour.path.size()), detour.time_s});
    std::ostringstream os;
    os.precision(3);
    os << request.source << ": " << leg << " is not valid (" << broken->message << "); replaced by a "
       << detour.path.size() << "-point " << ToString(request.detour.planner) << " detour in " << detour.time_s * 1e3
       << " ms";
    result.warnings.push_back(os.str());
  }
  // The reference that will be written, re-checked every 1 cm: a plan that fails is never written.
  if (planning) {
    if (auto failure = DenseRecheck(request.scene, reference, request.detour.recheck_step_m)) {
      std::ostringstream os;
      os << request.source << ": the planned reference fails the dense re-check at " << failure->arc_length_m
         << " m along it: " << failure->violation.message;
      throw Error(ErrorKind::kNoPlan, os.str());
    }
  }

  plan.controller = request.controller;
  plan.has_scene = true;
  plan.scene = request.scene;
  plan.reference = reference;
  plan.spacing = request.spacing;
  plan.smoothness_weight_m_per_deg = request.smoothness_weight_m_per_deg;
  plan.planning = ToString(request.planning);
  plan.seed = request.seed;
  if (request.spacing.kind == SpacingSpec::Kind::kOptimized) {
    internal::OptimizedPlan optimized = internal::OptimizeReference(reference, request);
    plan.waypoints = std::move(optimized.waypoints);
    plan.selected = optimized.selected;
    plan.legs = std::move(optimized.legs);
    plan.predicted = optimized.predicted;
    plan.solver = optimized.solver;
    result.optimizer = std::move(optimized.summary);
    result.pareto = std::move(optimized.pareto);
    if (result.optimizer.fell_back) result.warnings.push_back(request.source + ": " + result.optimizer.message);
    if (plan.predicted.completion_rate < 1.0) {
      std::ostringstream os;
      os.precision(3);
      os << request.source << ": the plan completed only " << plan.predicted.completion_rate * 100.0 << " % of its "
         << plan.predicted.trials << " verification flights (the rest ended stuck, timed out or in a collision; "
         << "simulate --metrics names each)";
      result.warnings.push_back(os.str());
    }
    return result;
  }
  for (const auto& p : UniformSpacing(reference, request.spacing.interval_m)) {
    control::Waypoint w;
    w.position = p;
    w.acceptance_radius_m = request.acceptance_radius_m;
    w.speed_mps = request.speed_mps;
    plan.waypoints.push_back(w);
  }
  AssignModes(request.controller, request.flight.executor.guard, plan.waypoints);
  plan.solver.status = "not_run";
  plan.solver.message = "uniform spacing: no optimisation";
  control::FlightOptions flight = request.flight;
  flight.executor.limits = control::RateLimits::FromPlant(request.plant);
  plan.predicted = Predict(plan, request.plant, flight, request.prediction_trials, request.seed);
  return result;
}

}  // namespace tetherplan::planner
