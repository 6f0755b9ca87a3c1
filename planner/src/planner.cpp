#include "tetherplan/planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "optimizer/optimize.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/flight_safety.hpp"
#include "tetherplan/planner/motion_validity.hpp"
#include "tetherplan/planner/safety.hpp"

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
  batch.plans.push_back({&plan.waypoints, plan.controller, &plan.reference, plan.smoothness_weight_m_per_deg});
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

namespace {

constexpr std::uint64_t kDetourStream = 0x64657400;  // "det"

// The reference for one set of per-leg margins: each straight leg of the input kept if it is valid
// in the scene grown by its margin, else replaced by an OMPL detour planned in that grown scene.
struct Reference {
  model::Polyline points;
  std::vector<int> leg_of_segment;  // the input leg (0-based) of each segment of `points`
  std::vector<double> margins;      // per input leg: the margin it was planned with
  std::vector<DetourRecord> detours;
  std::vector<std::string> warnings;
};

Reference BuildReference(const PlanRequest& request, const model::Polyline& corners,
                         const std::vector<double>& margins) {
  const bool planning = request.planning == PlanningMode::kAuto;
  Reference ref;
  ref.points.push_back(corners.front());
  ref.margins.assign(corners.size() - 1, 0.0);
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const Vec3 &a = corners[i - 1], &b = corners[i];
    double margin = planning ? margins[i - 1] : 0.0;
    Scene scene = margin > 0.0 ? InflateScene(request.scene, margin, a, b) : request.scene;
    const std::optional<Violation> broken = planning ? CheckMotion(scene, a, b) : std::nullopt;
    ref.margins[i - 1] = margin;
    if (!broken) {
      ref.points.push_back(b);
      ref.leg_of_segment.push_back(static_cast<int>(i - 1));
      continue;
    }
    // The reason in the real scene if the leg breaks it; else the margin's.
    const std::optional<Violation> real = margin > 0.0 ? CheckMotion(request.scene, a, b) : broken;
    std::ostringstream reason;
    reason.precision(3);
    if (real)
      reason << real->message;
    else
      reason << "it comes within the tracking margin " << margin << " m of an obstacle: " << broken->message;
    const std::string leg = "the leg from waypoint " + std::to_string(i) + " to " + std::to_string(i + 1);
    // Each attempt's detour seeded from the request's seed, its leg and the attempt: the same
    // request plans the same detours whatever was planned before it in the process.
    DetourOptions detour_options = request.detour;
    detour_options.seed = model::DeriveSeed(request.seed, kDetourStream + 8 * (i - 1));
    DetourResult detour = PlanDetour(scene, a, b, detour_options);
    // A margin that leaves no detour within the time limit is halved, twice, then dropped: the
    // verification flights judge what the smaller margin costs.  If the smaller margin makes the
    // straight leg valid, it is kept.
    bool straight = false;
    for (int halvings = 0; detour.status != DetourStatus::kFound && margin > 0.0 && !straight; ++halvings) {
      margin = halvings < 2 ? 0.5 * margin : 0.0;
      scene = margin > 0.0 ? InflateScene(request.scene, margin, a, b) : request.scene;
      straight = !CheckMotion(scene, a, b);
      detour_options.seed = model::DeriveSeed(request.seed, kDetourStream + 8 * (i - 1) + halvings + 1);
      if (!straight) detour = PlanDetour(scene, a, b, detour_options);
    }
    ref.margins[i - 1] = margin;
    if (straight) {
      ref.points.push_back(b);
      ref.leg_of_segment.push_back(static_cast<int>(i - 1));
      continue;
    }
    if (detour.status != DetourStatus::kFound) {
      std::ostringstream os;
      os.precision(3);
      os << request.source << ": " << leg << " is not valid (" << reason.str() << ") and " << detour.message;
      if (margins[i - 1] > 0.0) os << " (even with its tracking margin of " << margins[i - 1] << " m reduced)";
      throw Error(ErrorKind::kNoPlan, os.str());
    }
    // The detour, re-checked every 1 cm in the grown scene it was planned in.
    if (auto failure = DenseRecheck(scene, detour.path, request.detour.recheck_step_m)) {
      std::ostringstream os;
      os << request.source << ": the detour of " << leg << " fails the dense re-check at " << failure->arc_length_m
         << " m along it: " << failure->violation.message;
      throw Error(ErrorKind::kNoPlan, os.str());
    }
    ref.points.insert(ref.points.end(), detour.path.begin() + 1, detour.path.end());
    ref.leg_of_segment.insert(ref.leg_of_segment.end(), detour.path.size() - 1, static_cast<int>(i - 1));
    ref.detours.push_back({static_cast<int>(i), reason.str(), ToString(request.detour.planner),
                           static_cast<int>(detour.path.size()), detour.time_s});
    std::ostringstream os;
    os.precision(3);
    os << request.source << ": " << leg << " is not valid (" << reason.str() << "); replaced by a "
       << detour.path.size() << "-point " << ToString(request.detour.planner) << " detour in " << detour.time_s * 1e3
       << " ms";
    ref.warnings.push_back(os.str());
  }
  // The reference that will be written, re-checked every 1 cm in the real scene: a plan that fails
  // is never written.
  if (planning) {
    if (auto failure = DenseRecheck(request.scene, ref.points, request.detour.recheck_step_m)) {
      std::ostringstream os;
      os << request.source << ": the planned reference fails the dense re-check at " << failure->arc_length_m
         << " m along it: " << failure->violation.message;
      throw Error(ErrorKind::kNoPlan, os.str());
    }
  }
  return ref;
}

// The waypoints on a reference: the optimiser's choice, or uniform spacing and the paper's modes.
PlanResult SpacePlan(const PlanRequest& request, const Reference& ref) {
  PlanResult result;
  Plan& plan = result.plan;
  plan.detours = ref.detours;
  plan.controller = request.controller;
  plan.has_scene = true;
  plan.scene = request.scene;
  plan.reference = ref.points;
  plan.spacing = request.spacing;
  plan.smoothness_weight_m_per_deg = request.smoothness_weight_m_per_deg;
  plan.planning = ToString(request.planning);
  plan.seed = request.seed;
  if (request.spacing.kind == SpacingSpec::Kind::kOptimized) {
    internal::OptimizedPlan optimized = internal::OptimizeReference(ref.points, request);
    plan.waypoints = std::move(optimized.waypoints);
    plan.selected = optimized.selected;
    plan.legs = std::move(optimized.legs);
    plan.predicted = optimized.predicted;
    plan.solver = optimized.solver;
    result.optimizer = std::move(optimized.summary);
    result.pareto = std::move(optimized.pareto);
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

std::string Fixed3(double v) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << v;
  return os.str();
}

// The lowest extrapolated clearance, on a leg or at a corner, and where.
double LowestExtrapolated(const SafetyFlights& f, std::string* where = nullptr) {
  double low = ClearanceQuantiles::kNone;
  for (std::size_t l = 0; l < f.leg_clearance_low_m.size(); ++l)
    if (f.leg_clearance_low_m[l] < low) {
      low = f.leg_clearance_low_m[l];
      if (where) *where = "on leg " + std::to_string(l + 1);
    }
  for (std::size_t c = 0; c < f.corner_clearance_low_m.size(); ++c)
    if (f.corner_clearance_low_m[c] < low) {
      low = f.corner_clearance_low_m[c];
      if (where)
        *where = "within 1 m of waypoint " + std::to_string(c + 1) +
                 (c < f.corners.size() ? " " + Coordinates(f.corners[c]) : std::string()) +
                 ", a corner of the input that the plan cannot move";
    }
  return low;
}

// What the verification of the best plan that failed says about it (for exit 4).
std::string DescribeFailure(const SafetyFlights& f, const std::vector<double>& margins, double probability) {
  std::ostringstream os;
  if (f.collisions > 0)
    os << "the best collided in " << f.collisions << " of " << f.trials << " flights (first: " << f.first_collision
       << ")";
  else {
    std::string where;
    const double low = LowestExtrapolated(f, &where);
    os << "none of the best's " << f.trials << " flights collided, but its least clearance " << where
       << " extrapolates to " << Fixed3(low) << " m (its tail read at one flight in " << std::lround(1.0 / probability)
       << ")";
  }
  if (f.closest_obstacle >= 0)
    os << "; closest: " << ObstacleName(f.closest_obstacle) << " by the " << f.closest_by
       << ", least clearance UAV " << Fixed3(f.uav.min) << " m, tether " << Fixed3(f.tether.min) << " m";
  const double largest = margins.empty() ? 0.0 : *std::max_element(margins.begin(), margins.end());
  os << ", with margins up to " << Fixed3(largest) << " m";
  return os.str();
}

SafetyRecord Record(const SafetyFlights& f, const std::vector<double>& margins, const SafetyOptions& options,
                    std::size_t plants, double fraction, int rounds) {
  SafetyRecord r;
  r.has = true;
  r.trials = f.trials;
  r.plants = static_cast<int>(plants);
  r.band_fraction = fraction;
  r.tail_probability = options.tail_probability;
  r.rounds = rounds;
  r.collisions = f.collisions;
  r.completion_rate = f.trials > 0 ? static_cast<double>(f.completed) / f.trials : 1.0;
  for (std::size_t l = 0; l < margins.size(); ++l) {
    LegSafety leg;
    leg.leg = static_cast<int>(l + 1);
    leg.margin_m = margins[l];
    if (l < f.leg_deviation_m.size()) {
      leg.deviation_m = f.leg_deviation_m[l];
      leg.deviation_max_m = f.leg_deviation_max_m[l];
      leg.uav_clearance_min_m = f.leg_uav_clearance_m[l];
      leg.tether_clearance_min_m = f.leg_tether_clearance_m[l];
      leg.collisions = f.leg_collisions[l];
      leg.clearance_low_m = f.leg_clearance_low_m[l];
    }
    r.legs.push_back(leg);
  }
  for (std::size_t c = 0; c < f.corner_clearance_low_m.size(); ++c)
    r.corners.push_back({static_cast<int>(c + 1), f.corner_clearance_min_m[c], f.corner_clearance_low_m[c]});
  r.uav = f.uav;
  r.tether = f.tether;
  r.height = f.height;
  return r;
}

// Fewer collisions, then the larger least clearance.
bool SaferThan(const SafetyFlights& a, const SafetyFlights& b) {
  if (a.collisions != b.collisions) return a.collisions < b.collisions;
  return LowestExtrapolated(a) > LowestExtrapolated(b);
}

// One line per safety round, for plan --verbose.
std::string RoundReport(int round, const Plan& plan, const std::vector<double>& margins, const SafetyFlights& f) {
  std::ostringstream os;
  os << "safety: plan " << round << " (" << plan.waypoints.size() << " waypoints, " << plan.reference.size()
     << "-point reference, margins";
  for (double m : margins) os << " " << Fixed3(m);
  os << " m): " << f.collisions << " of " << f.trials << " flights collided"
     << (f.first_collision.empty() ? "" : " (first: " + f.first_collision + ")");
  if (std::isfinite(f.uav.min))
    os << "; least clearance UAV " << Fixed3(f.uav.min) << " m, tether " << Fixed3(f.tether.min) << " m";
  os << "; deviation";
  for (double d : f.leg_deviation_m) os << " " << Fixed3(d);
  os << " m; extrapolated least clearance";
  for (double c : f.leg_clearance_low_m) os << " " << (std::isfinite(c) ? Fixed3(c) : std::string("-"));
  os << " m, at the corners";
  for (double c : f.corner_clearance_low_m) os << " " << (std::isfinite(c) ? Fixed3(c) : std::string("-"));
  os << " m";
  return os.str();
}

// A leg fails on a collision, or on a least clearance whose extrapolated tail is below zero.
std::vector<char> FailingLegs(const SafetyFlights& f) {
  std::vector<char> failing(f.leg_collisions.size(), 0);
  for (std::size_t l = 0; l < failing.size(); ++l)
    failing[l] = f.leg_collisions[l] > 0 || f.leg_clearance_low_m[l] < 0.0;
  // A corner that fails: the legs that meet there (the way the plan arrives and leaves).
  for (std::size_t c = 0; c < f.corner_clearance_low_m.size(); ++c) {
    if (!(f.corner_clearance_low_m[c] < 0.0)) continue;
    if (c > 0 && c - 1 < failing.size()) failing[c - 1] = 1;
    if (c < failing.size()) failing[c] = 1;
  }
  return failing;
}

// Larger margins on the failing legs: by growth_m at least, to the flights' deviation at least.
// False when none could grow (all at max_margin_m).
bool GrowMargins(const SafetyFlights& f, const std::vector<char>& failing, const SafetyOptions& options,
                 std::vector<double>& margins) {
  bool grew = false;
  for (std::size_t l = 0; l < margins.size(); ++l) {
    if (!failing[l]) continue;
    const double next = std::min(options.max_margin_m, std::max(margins[l] + options.growth_m, f.leg_deviation_m[l]));
    if (next > margins[l]) {
      margins[l] = next;
      grew = true;
    }
  }
  return grew;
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
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (auto v = CheckPoint(request.scene, corners[i], planning)) {
      throw Error(ErrorKind::kInfeasible, request.source + ": waypoint " + std::to_string(i + 1) + " " +
                                              Coordinates(corners[i]) + ": " + v->message);
    }
  }
  const SafetyOptions& safety = request.safety;
  const std::size_t legs = corners.size() - 1;
  std::vector<double> margins(legs, 0.0);
  Reference ref = BuildReference(request, corners, margins);
  PlanResult result = SpacePlan(request, ref);
  int rounds = 1;
  // The warnings in order: merging, the reference's detours, then the spacing's.
  auto finish = [&](PlanResult& r, const Reference& used) {
    std::vector<std::string> all = warnings;
    all.insert(all.end(), used.warnings.begin(), used.warnings.end());
    all.insert(all.end(), r.warnings.begin(), r.warnings.end());
    r.warnings = std::move(all);
  };
  if (safety.trials == 0) {
    result.plan.safety.has = true;
    result.plan.safety.trials = 0;
    result.plan.safety.rounds = rounds;
    for (std::size_t l = 0; l < legs; ++l) result.plan.safety.legs.push_back(LegSafety{static_cast<int>(l + 1)});
    finish(result, ref);
    result.warnings.push_back(request.source +
                              ": the plan was not verified in flight (--safety-trials 0): nothing says it does not "
                              "collide");
    if (request.spacing.kind == SpacingSpec::Kind::kOptimized && result.plan.predicted.completion_rate < 1.0) {
      std::ostringstream os;
      os.precision(3);
      os << request.source << ": the plan completed only " << result.plan.predicted.completion_rate * 100.0
         << " % of the optimiser's " << result.plan.predicted.trials
         << " verification flights (the rest ended stuck, timed out or in a collision; simulate --metrics names each)";
      result.warnings.push_back(os.str());
    }
    return result;
  }

  // The safety flights: over the optimiser's band of plants, with the executor told the nominal one.
  model::PlantBandOptions band_options = request.optimizer.band;
  band_options.seed = request.seed;
  const std::vector<model::PlantParams> band = model::PlantBand(request.plant, band_options);
  control::FlightOptions flight = request.flight;
  flight.executor.controller = request.controller;
  const int legs_n = static_cast<int>(legs);
  auto fly = [&](const PlanResult& r, const Reference& used, int trials, std::uint64_t seed) {
    return FlySafety(r.plan.waypoints, used.points, used.leg_of_segment, legs_n, request.scene, band, request.plant, flight, trials,
                     safety.tail_probability, seed);
  };
  // Obstacles or not, the ground is there: a plan whose flights come down on it is re-planned
  // with a margin from it (the probe's first margins only where there are obstacles).
  const bool can_replan = planning;

  // 1. The probe: each leg's first margin from the no-margin plan's flights.
  if (can_replan && !request.scene.obstacles.empty()) {
    const SafetyFlights probe = fly(result, ref, safety.probe_trials, model::DeriveSeed(request.seed, 1));
    for (std::size_t l = 0; l < legs; ++l) margins[l] = std::min(probe.leg_deviation_m[l], safety.max_margin_m);
    Reference grown = BuildReference(request, corners, margins);
    if (grown.points != ref.points) {  // else the margins change nothing: the probe's plan stands
      ref = std::move(grown);
      result = SpacePlan(request, ref);
      ++rounds;
    }
  }
  // 2-3. Verify; re-plan with larger margins where flights came close, until one passes.
  SafetyFlights best;
  std::vector<double> best_margins;
  for (;;) {
    const SafetyFlights verified = fly(result, ref, safety.trials, request.seed);
    const std::vector<char> failing = FailingLegs(verified);
    if (request.log) request.log(RoundReport(rounds, result.plan, ref.margins, verified));
    if (std::none_of(failing.begin(), failing.end(), [](char f) { return f != 0; })) {
      result.plan.safety = Record(verified, ref.margins, safety, band.size(), band_options.fraction, rounds);
      finish(result, ref);
      if (verified.completed < verified.trials) {
        std::ostringstream os;
        os.precision(3);
        os << request.source << ": the plan completed only " << 100.0 * verified.completed / verified.trials
           << " % of its " << verified.trials
           << " safety flights (none collided; the rest ended stuck or timed out: simulate --metrics names each)";
        result.warnings.push_back(os.str());
      }
      return result;
    }
    if (best_margins.empty() || SaferThan(verified, best)) {
      best = verified;
      best_margins = ref.margins;
    }
    const std::string failure = request.source + ": no plan passed its safety verification in " +
                                std::to_string(rounds) +
                                " plan(s): " + DescribeFailure(best, best_margins, safety.tail_probability);
    if (!can_replan)
      throw Error(ErrorKind::kNoPlan,
                  failure + (planning ? "" : "; --planning off flies the input as it is, so it cannot be re-planned"));
    if (rounds >= safety.max_rounds) throw Error(ErrorKind::kNoPlan, failure);
    margins = ref.margins;  // as planned: a margin that left no detour was reduced
    if (!GrowMargins(verified, failing, safety, margins))
      throw Error(ErrorKind::kNoPlan, failure + " (the largest allowed)");
    Reference grown;
    try {
      grown = BuildReference(request, corners, margins);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::kNoPlan) throw;
      throw Error(ErrorKind::kNoPlan, failure + "; with larger margins: " + e.what());
    }
    if (grown.points == ref.points)
      throw Error(ErrorKind::kNoPlan, failure +
                                          "; larger margins leave the plan as it is (the flights come close where "
                                          "the leg's own ends leave no room)");
    ref = std::move(grown);
    result = SpacePlan(request, ref);
    ++rounds;
  }
}

}  // namespace tetherplan::planner
