// The safety stage of MakePlan (planner.hpp): the plan flown over the band before it is written,
// re-planned with larger tracking margins where its flights came close (docs/safety.md).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "text_util.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/safety_verification.hpp"

namespace tetherplan::planner {

namespace {

using internal::Coordinates;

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

// A verification its flights cannot decide: no contact, some tail below zero at its slope's upper
// bound, every tail at or above zero as fitted.
bool Undecided(const SafetyFlights& f, const std::vector<char>& failing, const SafetyOptions& options) {
  return options.resolve_factor > 1 && f.collisions == 0 && f.least_fitted_m >= 0.0 &&
         std::any_of(failing.begin(), failing.end(), [](char x) { return x != 0; });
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

// A plan not flown before it is written (--safety-trials 0): its safety block says so, and so do
// its warnings.
void Unverified(const PlanRequest& request, std::size_t legs, PlanResult& result) {
  result.plan.safety.has = true;
  result.plan.safety.trials = 0;
  result.plan.safety.rounds = 1;
  for (std::size_t l = 0; l < legs; ++l) result.plan.safety.legs.push_back(LegSafety{static_cast<int>(l + 1)});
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
}

// The reference re-planned with larger margins for a plan that failed (`failure` says how);
// Error(kNoPlan) if it cannot be, or if the margins leave it as it was.
Reference Regrown(const ReferenceRequest& reference, const std::vector<double>& margins, const Reference& was,
                  const std::string& failure) {
  Reference grown;
  try {
    grown = BuildReference(reference, margins, was.margins);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::kNoPlan) throw;
    throw Error(ErrorKind::kNoPlan, failure + "; with larger margins: " + e.what());
  }
  if (grown.points == was.points)
    throw Error(ErrorKind::kNoPlan, failure +
                                        "; larger margins leave the plan as it is (the flights come close where "
                                        "the leg's own ends leave no room)");
  return grown;
}

// A plan none of whose safety flights collided, but some of which did not complete.
std::string IncompleteWarning(const PlanRequest& request, const SafetyFlights& verified) {
  std::ostringstream os;
  os.precision(3);
  os << request.source << ": the plan completed only " << 100.0 * verified.completed / verified.trials << " % of its "
     << verified.trials
     << " safety flights (none collided; the rest ended stuck or timed out: simulate --metrics names each)";
  return os.str();
}

}  // namespace

// The safety flights' plants: the optimiser's band (seeded by the request) and its slow, disturbed
// corner (model::StressedCorner) — the plants a plan meets are often off in every field at once,
// which the band's Latin hypercube almost never draws.
std::vector<model::PlantParams> SafetyBand(const PlanRequest& request) {
  model::PlantBandOptions options = request.optimizer.band;
  options.seed = request.seed;
  std::vector<model::PlantParams> band = model::PlantBand(request.plant, options);
  if (band.size() > 1 && options.fraction > 0.0) band.push_back(model::StressedCorner(request.plant, options.fraction));
  return band;
}


PlanResult VerifySafety(const PlanRequest& request, const ReferenceRequest& reference, Reference ref,
                        PlanResult result) {
  const SafetyOptions& safety = request.safety;
  const bool planning = reference.planning;
  const std::size_t legs = reference.corners.size() - 1;
  std::vector<double> margins(legs, 0.0);
  int rounds = 1;
  // The warnings in order: the reference's detours, then the spacing's.
  auto finish = [&](PlanResult& r, const Reference& used) {
    std::vector<std::string> all = used.warnings;
    all.insert(all.end(), r.warnings.begin(), r.warnings.end());
    r.warnings = std::move(all);
  };
  if (safety.trials == 0) {
    finish(result, ref);
    Unverified(request, legs, result);
    return result;
  }

  // The safety flights: over the band, with the executor told the nominal plant.
  const std::vector<model::PlantParams> band = SafetyBand(request);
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
    Reference grown = BuildReference(reference, margins);
    if (grown.points != ref.points) {  // else the margins change nothing: the probe's plan stands
      ref = std::move(grown);
      result = SpaceReference(request, ref);
      ++rounds;
    }
  }
  // 2-3. Verify; re-plan with larger margins where flights came close, until one passes.
  SafetyFlights best;
  std::vector<double> best_margins;
  for (;;) {
    SafetyFlights verified = fly(result, ref, safety.trials, request.seed);
    std::vector<char> failing = FailingLegs(verified);
    if (Undecided(verified, failing, safety)) {
      // The tails pass as fitted and fail at their bound: more flights (the same ones first) decide.
      if (request.log) request.log(RoundReport(rounds, result.plan, ref.margins, verified) + "; undecided, flown again");
      verified = fly(result, ref, safety.trials * safety.resolve_factor, request.seed);
      failing = FailingLegs(verified);
    }
    if (request.log) request.log(RoundReport(rounds, result.plan, ref.margins, verified));
    if (std::none_of(failing.begin(), failing.end(), [](char f) { return f != 0; })) {
      result.plan.safety = Record(verified, ref.margins, safety, band.size(), request.optimizer.band.fraction, rounds);
      finish(result, ref);
      if (verified.completed < verified.trials) result.warnings.push_back(IncompleteWarning(request, verified));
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
    ref = Regrown(reference, margins, ref, failure);
    result = SpaceReference(request, ref);
    ++rounds;
  }
}

}  // namespace tetherplan::planner
