#include "tetherplan/planner/optimizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <sstream>

#include "spacing_problem.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::planner {

std::string OptimizerOptions::Validate() const {
  std::string why = bounds.Validate();
  if (why.empty()) why = band.Validate();
  if (!why.empty()) return why;
  std::ostringstream os;
  if (calibration_observations < 1 || calibration_observations > 100000)
    os << "calibration_observations " << calibration_observations << " must be within [1, 100000]";
  else if (min_calibration_flights < 1 || max_calibration_flights < min_calibration_flights ||
           max_calibration_flights > 10000)
    os << "calibration flights [" << min_calibration_flights << ", " << max_calibration_flights
       << "] must satisfy 1 <= min <= max <= 10000";
  else if (min_verification_trials < 1 || verification_trials < min_verification_trials || verification_trials > 10000)
    os << "verification trials " << verification_trials << " (min " << min_verification_trials
       << ") must satisfy 1 <= min <= trials <= 10000";
  else if (!(std::isfinite(verification_budget_s) && verification_budget_s > 0.0))
    os << "verification_budget_s " << verification_budget_s << " must be finite and > 0";
  else if (search_rounds < 0 || search_rounds > 10)
    os << "search_rounds " << search_rounds << " must be within [0, 10]";
  else if (!(search_step_standard_errors >= 0.0 && search_step_standard_errors <= 100.0))
    os << "search_step_standard_errors " << search_step_standard_errors << " must be within [0, 100]";
  else if (finalists < 0 || finalists > 20)
    os << "finalists " << finalists << " must be within [0, 20]";
  else if (long_path_finalists < 0 || long_path_finalists > 20)
    os << "long_path_finalists " << long_path_finalists << " must be within [0, 20]";
  else if (uniform_alternatives < 1 || uniform_alternatives > 5)
    os << "uniform_alternatives " << uniform_alternatives << " must be within [1, 5]";
  else if (!(std::isfinite(max_cpu_time_s) && max_cpu_time_s > 0.0 && max_cpu_time_s <= 3600.0))
    os << "max_cpu_time_s " << max_cpu_time_s << " must be within (0, 3600]";
  else if (max_iterations < 0 || max_iterations > 100000)
    os << "max_iterations " << max_iterations << " must be within [0, 100000]";
  return os.str();
}

std::string OptimizerSummary::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  if (!model_note.empty()) os << "optimizer: " << model_note << "\n";
  if (calibration_flights == 0 && !model_source.empty()) {
    os << "optimizer: " << legs << " legs; predicted by the " << model_source << "\n";
  } else {
  os << "optimizer: " << legs << " legs; calibrated on " << calibration_flights << " flights ("
     << calibration_observations << " leg observations; velocity fit " << model.velocity.observations
     << " obs, rms " << model.velocity.error_rms_residual_m << " m / " << model.velocity.angle_rms_residual_deg
     << " deg; position fit " << model.position.observations << " obs, rms " << model.position.error_rms_residual_m
     << " m / " << model.position.angle_rms_residual_deg << " deg) in " << calibration_time_s * 1e3 << " ms\n";
  }
  os << "optimizer: Ipopt " << ipopt_status << " after " << ipopt_iterations << " iterations, model J "
     << relaxed_objective << " relaxed, " << rounded_objective << " rounded, in " << solve_time_s * 1e3 << " ms\n";
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const VerifiedCandidate& c = candidates[i];
    os << "optimizer: " << (static_cast<int>(i) == chosen ? "* " : "  ") << c.name;
    for (const std::string& same : c.same_as) os << " = " << same;
    os << " (" << c.waypoints << " waypoints): model J " << c.model_objective << ", flown J " << c.objective << " (CTE "
       << c.cross_track_error_m << " m, angle " << c.angular_difference_deg << " deg, completed "
       << c.completion_rate * 100.0 << " %, band J " << c.objective_min << "-" << c.objective_max << ") over "
       << c.trials << " trials\n";
  }
  if (runner_up >= 0)
    os << "optimizer: paired against " << candidates[static_cast<std::size_t>(runner_up)].name << ": J difference "
       << paired_difference << " +- " << paired_standard_error << " (standard error) over " << paired_trials
       << " common trials\n";
  os << "optimizer: verification in " << verification_time_s * 1e3 << " ms";
  if (fell_back) os << "; fell back: " << message;
  os << "\n";
  return os.str();
}

namespace internal {

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// Distinct streams of the plan's seed.
constexpr std::uint64_t kCalibrationStream = 0x63616c00;   // "cal"
constexpr std::uint64_t kVerificationStream = 0x76657200;  // "ver"

double Uniform(model::Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); }

// The flights of candidates over the band, in one batch: trial t of each in plant t mod |band|
// with seed t, the same for every candidate (common random numbers), so their differences are
// not noise.  Trials first_trial ... first_trial + trials - 1 of each list, each judged against the
// scene as `simulate` judges it (a trial that touches an obstacle ends `collision`, and does not
// count as completed).  One batch keeps both cores busy across candidates, where a batch per
// candidate waited at each candidate's slowest flight.
std::vector<std::vector<control::TrialMetrics>> FlyOverBand(const std::vector<const control::WaypointList*>& lists,
                                                            const OptimizerRequest& request, const Calibration& cal,
                                                            int trials, double weight, int first_trial) {
  FlightBatch batch;
  for (std::size_t p = 0; p < lists.size(); ++p) {
    batch.plans.push_back({lists[p], cal.flight.executor.controller, &request.reference, weight, &request.scene});
    const std::vector<BatchFlight> f = TrialsOverBand(static_cast<int>(p), static_cast<int>(cal.band.size()), trials,
                                                      request.seed, kVerificationStream, first_trial);
    batch.flights.insert(batch.flights.end(), f.begin(), f.end());
  }
  batch.plants = cal.band;
  batch.told = request.plant;
  batch.options = cal.flight;
  const std::vector<FlownFlight> flown = FlyBatch(batch);
  std::vector<std::vector<control::TrialMetrics>> out;
  for (std::size_t p = 0; p < lists.size(); ++p) out.push_back(MetricsOf(flown, p * static_cast<std::size_t>(trials), trials));
  return out;
}

VerifiedCandidate Summarise(const std::string& name, const control::WaypointList& waypoints, double model_objective,
                            const std::vector<control::TrialMetrics>& metrics, std::size_t band_size) {
  VerifiedCandidate c;
  c.name = name;
  c.waypoints = static_cast<int>(waypoints.size());
  c.model_objective = model_objective;
  const control::AggregateMetrics a = control::Aggregate(metrics);
  c.objective = a.objective;
  c.cross_track_error_m = a.cross_track_error_mean_m;
  c.angular_difference_deg = a.angular_difference_mean_deg;
  c.completion_rate = a.completion_rate;
  c.trials = a.trials;
  // Per plant of the band.
  c.objective_min = 1e300;
  c.objective_max = -1e300;
  c.completion_min = 1.0;
  for (std::size_t p = 0; p < band_size; ++p) {
    std::vector<control::TrialMetrics> mine;
    for (std::size_t t = p; t < metrics.size(); t += band_size) mine.push_back(metrics[t]);
    if (mine.empty()) continue;
    const control::AggregateMetrics pa = control::Aggregate(mine);
    c.objective_min = std::min(c.objective_min, pa.objective);
    c.objective_max = std::max(c.objective_max, pa.objective);
    c.completion_min = std::min(c.completion_min, pa.completion_rate);
  }
  if (c.objective_min > c.objective_max) c.objective_min = c.objective_max = c.objective;
  return c;
}

// The choices a uniform plan at interval H makes (the paper's rule, the request's speed and radius).
// With `position_legs`, every leg is flown by position control (the composite's variant that
// equals the paper's position controller away from the apex).
std::vector<LegChoice> UniformChoices(const std::vector<LegGeometry>& legs, double interval_m,
                                      const OptimizerRequest& request, bool position_legs = false) {
  std::vector<LegChoice> out;
  for (const LegGeometry& leg : legs)
    out.push_back(LegChoice{static_cast<double>(UniformParts(leg.start, leg.end, interval_m)), request.speed_mps,
                            request.acceptance_radius_m, leg.velocity_allowed && !position_legs ? 1.0 : 0.0});
  return out;
}

// The share's admissible values for a leg.
std::vector<double> Shares(const LegGeometry& leg, control::ControllerKind controller) {
  if (controller == control::ControllerKind::kVelocity) return {1.0};
  if (controller == control::ControllerKind::kPosition || !leg.velocity_allowed) return {0.0};
  return {0.0, 1.0};
}

// The model's best of the choices offered for one leg; the first offered wins a tie.
struct BestChoice {
  const SpacingProblem& problem;
  const LegGeometry& leg;
  LegChoice best;
  double value = 1e300;
  void Offer(const LegChoice& c) { Offer(c, problem.model.Leg(leg, c, problem.smoothness_weight_m_per_deg, false).value); }
  void Offer(const LegChoice& c, double v) {
    if (v < value) {
      value = v;
      best = c;
    }
  }
  // c at each of the shares (Shares(): at most two), all read from one evaluation, in order.
  void OfferAtShares(LegChoice c, const std::vector<double>& shares) {
    std::array<LegObjective, 2> at;
    const int n = static_cast<int>(shares.size());
    problem.model.LegAtShares(leg, c, problem.smoothness_weight_m_per_deg, shares.data(), n, at.data());
    for (int k = 0; k < n; ++k) {
      c.velocity_share = shares[static_cast<std::size_t>(k)];
      Offer(c, at[static_cast<std::size_t>(k)].value);
    }
  }
};

}  // namespace

// The best point of a coarse grid, leg by leg (J is a sum over the legs): Ipopt's start.  With the
// plant-aware model the grid is judged in the band's first plant (the one the plan is for) alone:
// a start, not the answer, at an eighth of the cost (500 points a leg).
std::vector<LegChoice> GridStart(const SpacingProblem& problem) {
  std::vector<double> lower, upper;
  problem.Bounds(lower, upper);
  SpacingProblem judged = problem;
  std::vector<model::PlantParams> nominal;
  if (problem.model.plant_aware && problem.model.band->size() > 1) {
    nominal.push_back(problem.model.band->front());
    judged.model.band = &nominal;
    judged.model.prepared.clear();
    judged.model.Prepare(*problem.legs);
  }
  std::vector<LegChoice> out(problem.legs->size());
  std::unique_ptr<control::WorkerTeam> team;
  if (problem.model.EvaluationsPayForThreads(problem.legs->size())) team = std::make_unique<control::WorkerTeam>();
  ForEachLeg(problem.legs->size(), [&](int i) {
    const LegGeometry& leg = (*problem.legs)[i];
    const double* lo = &lower[kVariablesPerLeg * i];
    const double* hi = &upper[kVariablesPerLeg * i];
    BestChoice grid{judged, leg, LegChoice{}};
    constexpr int kCounts = 10, kSpeeds = 5, kRadii = 5;
    const std::vector<double> shares = Shares(leg, problem.model.controller);
    for (int a = 0; a < kCounts; ++a) {
      const double x = std::round(std::exp(std::log(hi[0]) * a / (kCounts - 1)));
      for (int b = 0; b < kSpeeds; ++b)
        for (int c = 0; c < kRadii; ++c)
          grid.OfferAtShares({std::clamp(x, lo[0], hi[0]), lo[1] + (hi[1] - lo[1]) * b / (kSpeeds - 1),
                              lo[2] + (hi[2] - lo[2]) * c / (kRadii - 1), shares[0]},
                             shares);
    }
    out[i] = grid.best;
  }, team.get());
  return out;
}

namespace {

// Integer counts and a definite primitive per leg: the better (on the model) of floor and ceil,
// and of the two primitives; speed and radius kept to the millimetre.
std::vector<LegChoice> Round(const SpacingProblem& problem, const std::vector<LegChoice>& relaxed) {
  std::vector<LegChoice> out(relaxed.size());
  std::unique_ptr<control::WorkerTeam> team;
  if (problem.model.EvaluationsPayForThreads(relaxed.size())) team = std::make_unique<control::WorkerTeam>();
  ForEachLeg(relaxed.size(), [&](int i) {
    const LegGeometry& leg = (*problem.legs)[i];
    LegChoice base = relaxed[i];
    base.speed_mps = std::clamp(std::round(base.speed_mps * 1000.0) / 1000.0, leg.min_speed_mps, leg.max_speed_mps);
    base.acceptance_radius_m = std::clamp(std::round(base.acceptance_radius_m * 1000.0) / 1000.0,
                                          leg.min_acceptance_radius_m, leg.max_acceptance_radius_m);
    BestChoice rounded{problem, leg, base};
    const double lo = std::clamp(std::floor(relaxed[i].segments), 1.0, leg.max_segments);
    const double hi = std::clamp(std::ceil(relaxed[i].segments), 1.0, leg.max_segments);
    const std::vector<double> shares = Shares(leg, problem.model.controller);
    for (int end = 0; end < (hi > lo ? 2 : 1); ++end) {  // an integer count is offered once
      LegChoice c = base;
      c.segments = end == 0 ? lo : hi;
      rounded.OfferAtShares(c, shares);
      // With the plant-aware model the composite may also fly a velocity leg through the apex
      // without its guard, where the model says the plant lets it (no trap: the dynamic plant).
      if (problem.model.plant_aware && problem.model.controller == control::ControllerKind::kComposite) {
        c.velocity_share = 1.0;
        c.guarded = false;
        rounded.Offer(c);
      }
    }
    out[static_cast<std::size_t>(i)] = rounded.best;
  }, team.get());
  return out;
}

struct Solved {
  IpoptOutcome ipopt;
  std::vector<LegChoice> rounded;
  double rounded_objective = 0.0;
};

Solved Solve(const Predictor& model, const std::vector<LegGeometry>& legs, double weight,
             const OptimizerRequest& request) {
  SpacingProblem problem;
  problem.model = model;
  problem.legs = &legs;
  problem.smoothness_weight_m_per_deg = weight;
  problem.nominal_speed_mps = request.speed_mps;
  IpoptSettings settings;
  settings.max_cpu_time_s = request.options.max_cpu_time_s;
  settings.max_iterations = request.options.max_iterations;
  Solved s;
  s.ipopt = SolveWithIpopt(problem, GridStart(problem), settings);
  if (s.ipopt.succeeded) {
    s.rounded = Round(problem, s.ipopt.choices);
    s.rounded_objective = model.Plan(legs, s.rounded, weight).objective;
  }
  return s;
}

std::string UniformName(double h) {
  std::ostringstream os;
  os << "uniform:" << h;
  return os.str();
}

}  // namespace

}  // namespace internal

Calibration CalibratePrediction(const OptimizerRequest& request) {
  using namespace internal;
  const model::Polyline& reference = request.reference;
  const OptimizerOptions& opt = request.options;
  const std::string why = opt.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, "optimizer: " + why);
  const control::ControllerKind controller = request.controller;
  Calibration cal;
  model::PlantBandOptions band_options = opt.band;
  band_options.seed = request.seed;
  cal.band = model::PlantBand(request.plant, band_options);
  cal.flight = request.flight;
  cal.flight.executor.controller = controller;
  // The executor is configured for the plant it was told about; the band's plants differ from it
  // as a real airframe does.
  cal.flight.executor.limits = control::RateLimits::FromPlant(request.plant);
  cal.legs = DescribeLegs(reference, controller, cal.flight.executor.guard, request.plant, opt.bounds);
  const int legs = static_cast<int>(cal.legs.size());
  cal.model.controller = controller;

  // The plant-aware model, when the whole band lies inside what it was trained on.
  const PlantAwareModel* pooled =
      opt.model ? opt.model : (opt.use_shipped_model ? &ShippedModel(request.plant.model) : nullptr);
  if (pooled && !pooled->empty()) {
    std::string outside = pooled->OutsideBand(request.plant);
    for (std::size_t k = 0; k < cal.band.size() && outside.empty(); ++k) outside = pooled->OutsideBand(cal.band[k]);
    if (outside.empty()) {
      cal.plant_aware = pooled;
      cal.model_source = std::string("plant-aware model (") + (opt.model ? "given" : "shipped") + ", " +
                         model::ToString(pooled->plant_model) + ")";
      return cal;
    }
    cal.model_note = "the band of plants leaves the " + std::string(opt.model ? "given" : "shipped") +
                     " model's trained band (" + outside + "): calibrated on this plan's flights instead";
  }
  cal.model_source = "calibrated on this plan's flights";

  // Every flight draws a random choice per leg (a randomised design within each flight).
  const int primitives = controller == control::ControllerKind::kComposite ? 2 : 1;
  const int flights = std::clamp((primitives * opt.calibration_observations + legs - 1) / std::max(legs, 1),
                                 opt.min_calibration_flights, opt.max_calibration_flights);
  // Each flight its own plan: a random choice per leg, drawn on the flight's seed.
  std::vector<std::vector<LegChoice>> choices(static_cast<std::size_t>(flights));
  std::vector<std::vector<int>> first(static_cast<std::size_t>(flights));
  std::vector<control::WaypointList> waypoints(static_cast<std::size_t>(flights));
  FlightBatch batch;
  for (int f = 0; f < flights; ++f) {
    const std::uint64_t seed = model::DeriveSeed(request.seed, internal::kCalibrationStream + f);
    model::Rng rng(seed);
    for (const LegGeometry& leg : cal.legs) {
      LegChoice c;
      c.segments = std::round(std::exp(std::log(leg.max_segments) * rng.Uniform01()));
      c.speed_mps = internal::Uniform(rng, leg.min_speed_mps, leg.max_speed_mps);
      c.acceptance_radius_m = internal::Uniform(rng, leg.min_acceptance_radius_m, leg.max_acceptance_radius_m);
      const std::vector<double> shares = internal::Shares(leg, controller);
      c.velocity_share = shares[shares.size() == 1 ? 0 : (rng.Uniform01() < 0.5 ? 0 : 1)];
      choices[f].push_back(c);
    }
    waypoints[f] = BuildWaypoints(cal.legs, choices[f], controller, request.acceptance_radius_m, &first[f],
                                  cal.flight.executor.guard);
    batch.flights.push_back({f, f % static_cast<int>(cal.band.size()), f, seed});
  }
  for (const control::WaypointList& w : waypoints) batch.plans.push_back({&w, controller});
  batch.plants = cal.band;
  batch.told = request.plant;
  batch.options = cal.flight;
  std::vector<std::vector<LegObservation>> per_flight(static_cast<std::size_t>(flights));
  batch.observe = [&](int f, const FlownFlight& flown) {
    per_flight[f] = ObserveLegs(flown.record, reference, cal.legs, choices[f], first[f]);
  };
  FlyBatch(batch);
  std::vector<LegObservation> observations;
  for (const auto& v : per_flight) observations.insert(observations.end(), v.begin(), v.end());
  cal.flights = flights;
  cal.observations = static_cast<int>(observations.size());
  cal.model = FitPredictionModel(controller, cal.legs, observations);
  cal.leg_observations = std::move(observations);
  return cal;
}

namespace internal {
namespace {

// A plan the verification may keep: its per-leg choices and what the model expects of it.
struct Candidate {
  std::string name;
  std::vector<LegChoice> choices;
  double model_objective;
  const std::vector<LegGeometry>* legs;  // the legs the choices are for
};

// The optimised plan's neighbours in speed, acceptance radius and density: the same primitives,
// every leg's speed, radius or waypoint count scaled (within the leg's bounds).  The model's bias
// in these is what flights measure best, so the verification may correct it (issue 21, item 4).
// The speed is scaled only where a leg flies velocity control (SpeedMatters): position control has
// no speed (Eq. 3-4: the PD loops drive to the waypoint), so on a plan of position legs the speed
// neighbours would fly exactly the optimised plan's flights; as they are, they are the same plan and
// dropped (BuildCandidates).
struct NeighbourStep {
  const char* name;
  double speed_factor, radius_factor, count_factor;
};
constexpr NeighbourStep kNeighbours[] = {
    {"optimized:slower", 0.8, 1.0, 1.0},       {"optimized:faster", 1.25, 1.0, 1.0},
    {"optimized:tighter", 1.0, 0.75, 1.0},     {"optimized:wider", 1.0, 1.0 / 0.75, 1.0},
    {"optimized:sparser", 1.0, 1.0, 1.0 / 1.5}, {"optimized:denser", 1.0, 1.0, 1.5}};

// Whether any waypoint of the leg may fly velocity control, by BuildWaypoints' rule: where its
// speed matters.  A composite leg near the apex (not velocity_allowed) gets AssignModes' modes sub-leg
// by sub-leg, and its sub-legs away from the apex fly velocity control whatever its share.
bool SpeedMatters(const LegGeometry& leg, const LegChoice& c, control::ControllerKind controller) {
  if (controller == control::ControllerKind::kPosition) return false;
  if (controller == control::ControllerKind::kVelocity || !leg.velocity_allowed) return true;
  return c.velocity_share >= 0.5;
}

std::vector<LegChoice> Neighbour(const std::vector<LegGeometry>& legs, const std::vector<LegChoice>& choices,
                                 const NeighbourStep& step, control::ControllerKind controller) {
  std::vector<LegChoice> out = choices;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const LegGeometry& leg = legs[i];
    LegChoice& c = out[i];
    if (SpeedMatters(leg, c, controller))
      c.speed_mps = std::clamp(std::round(c.speed_mps * step.speed_factor * 1000.0) / 1000.0, leg.min_speed_mps,
                               leg.max_speed_mps);
    c.acceptance_radius_m = std::clamp(std::round(c.acceptance_radius_m * step.radius_factor * 1000.0) / 1000.0,
                                       leg.min_acceptance_radius_m, leg.max_acceptance_radius_m);
    c.segments = std::clamp(std::round(c.segments * step.count_factor), 1.0, leg.max_segments);
  }
  return out;
}

// The local search's candidates round a plan the flights rank first: its neighbours, named after
// it ("uniform:1+faster", "optimized:sparser+wider").
std::vector<Candidate> LeaderNeighbours(const OptimizerRequest& request, const Predictor& predictor,
                                        const Candidate& leader) {
  std::vector<Candidate> out;
  for (const NeighbourStep& step : kNeighbours) {
    const std::string suffix = std::string(step.name).substr(std::string("optimized:").size());
    std::vector<LegChoice> c = Neighbour(*leader.legs, leader.choices, step, request.controller);
    const double model_j = predictor.Plan(*leader.legs, c, request.smoothness_weight_m_per_deg).objective;
    out.push_back({leader.name + "+" + suffix, std::move(c), model_j, leader.legs});
  }
  return out;
}

// The uniform plans the model ranks highest: uniform_alternatives densities, each also with
// position legs for the composite.  They do not depend on the solve.
std::vector<Candidate> UniformCandidates(const OptimizerRequest& request, const Calibration& cal,
                                         const Predictor& predictor) {
  const double w = request.smoothness_weight_m_per_deg;
  std::vector<Candidate> uniform;
  bool any_velocity_leg = false;
  for (const LegGeometry& leg : cal.legs) any_velocity_leg = any_velocity_leg || leg.velocity_allowed;
  for (double h : kPaperIntervalsM) {
    std::vector<LegChoice> c = UniformChoices(cal.legs, h, request);
    uniform.push_back({UniformName(h), c, predictor.Plan(cal.legs, c, w).objective, &cal.legs});
    // The composite may fly any leg by position control: the same density with position legs.
    if (request.controller == control::ControllerKind::kComposite && any_velocity_leg) {
      std::vector<LegChoice> p = UniformChoices(cal.legs, h, request, true);
      uniform.push_back({UniformName(h) + "/position", p, predictor.Plan(cal.legs, p, w).objective, &cal.legs});
    }
  }
  std::stable_sort(uniform.begin(), uniform.end(),
                   [](const Candidate& a, const Candidate& b) { return a.model_objective < b.model_objective; });
  const int variants = static_cast<int>(uniform.size()) / 5;
  uniform.resize(static_cast<std::size_t>(
      std::min<int>(static_cast<int>(uniform.size()), request.options.uniform_alternatives * variants)));
  return uniform;
}

// The optimised plan and its neighbours first (when Ipopt succeeded), then the uniform plans.
std::vector<Candidate> Candidates(const OptimizerRequest& request, const Predictor& predictor,
                                  const std::vector<LegGeometry>& optimised_legs, const Solved& solved, bool optimised,
                                  const std::vector<Candidate>& uniform) {
  const double w = request.smoothness_weight_m_per_deg;
  std::vector<Candidate> candidates;
  if (optimised) {
    candidates.push_back({"optimized", solved.rounded, solved.rounded_objective, &optimised_legs});
    for (const NeighbourStep& step : kNeighbours) {
      std::vector<LegChoice> c = Neighbour(optimised_legs, solved.rounded, step, request.controller);
      candidates.push_back({step.name, c, predictor.Plan(optimised_legs, c, w).objective, &optimised_legs});
    }
  }
  candidates.insert(candidates.end(), uniform.begin(), uniform.end());
  return candidates;
}

bool SameWaypoints(const control::WaypointList& a, const control::WaypointList& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].position != b[i].position || a[i].mode != b[i].mode || a[i].speed_mps != b[i].speed_mps ||
        a[i].acceptance_radius_m != b[i].acceptance_radius_m || a[i].guarded != b[i].guarded)
      return false;
  return true;
}

// Each candidate's waypoints; a candidate that flies the same waypoints as an earlier one is
// dropped (uniform:3 is uniform:1.5 on a path of short legs; a neighbour whose legs are all at a
// bound is the optimised plan) and its name kept in `same_as` of the one that stays, so that no
// flight is flown twice.
void BuildCandidates(const OptimizerRequest& request, const Calibration& cal, std::vector<Candidate>& candidates,
                     std::vector<control::WaypointList>& lists, std::vector<std::vector<std::string>>& same_as) {
  std::vector<Candidate> kept;
  for (Candidate& c : candidates) {
    control::WaypointList wl =
        BuildWaypoints(*c.legs, c.choices, request.controller, request.acceptance_radius_m, nullptr, cal.flight.executor.guard);
    std::size_t k = 0;
    while (k < lists.size() && !SameWaypoints(lists[k], wl)) ++k;
    if (k < lists.size()) {
      same_as[k].push_back(c.name);
      continue;
    }
    lists.push_back(std::move(wl));
    same_as.emplace_back();
    kept.push_back(std::move(c));
  }
  candidates = std::move(kept);
}

// The paired difference of plans a and b, trial by trial on the flights both flew and completed
// (common random numbers: the same plant and seed for each trial): mean a - b, its standard error.
struct Paired {
  double difference = 0.0, standard_error = 0.0;
  int trials = 0;
};
Paired Pair(const std::vector<control::TrialMetrics>& a, const std::vector<control::TrialMetrics>& b) {
  double sum = 0.0, sum2 = 0.0;
  Paired p;
  for (std::size_t t = 0; t < std::min(a.size(), b.size()); ++t) {
    if (!a[t].completed || !b[t].completed) continue;
    const double d = a[t].objective - b[t].objective;
    sum += d;
    sum2 += d * d;
    ++p.trials;
  }
  const double n = p.trials;
  if (p.trials > 0) p.difference = sum / n;
  if (p.trials > 1) p.standard_error = std::sqrt(std::max(0.0, (sum2 - n * p.difference * p.difference) / (n - 1)) / n);
  return p;
}

// Flights already flown (FlyWhileSolving): waypoint lists and their first round, trials 0 ... trials - 1.
struct Flown {
  std::vector<control::WaypointList> lists;
  std::vector<std::vector<control::TrialMetrics>> metrics;
};

// The verification's state: the candidates (with their waypoint lists and the names of those that
// fly the same), their flights so far, and their ranking.
struct Verification {
  const OptimizerRequest& request;
  const Calibration& cal;
  const Predictor& predictor;
  int trials;  // the first round's
  std::vector<Candidate>& candidates;
  std::vector<control::WaypointList>& lists;
  std::vector<std::vector<std::string>>& same_as;
  OptimizerSummary& summary;
  std::vector<std::vector<control::TrialMetrics>> flown;
  std::vector<int> order;  // the candidates that may be chosen, best first

  VerifiedCandidate Summarise(std::size_t k) const {
    VerifiedCandidate v =
        internal::Summarise(candidates[k].name, lists[k], candidates[k].model_objective, flown[k], cal.band.size());
    v.same_as = same_as[k];
    return v;
  }
  // The better of two has more trials completed, then the lower mean J; the earlier wins a tie
  // (the optimised plan comes first).
  bool Better(int a, int b) const {
    const VerifiedCandidate &x = summary.candidates[a], &y = summary.candidates[b];
    if (x.completion_rate != y.completion_rate) return x.completion_rate > y.completion_rate;
    if (x.objective != y.objective) return x.objective < y.objective;
    return a < b;
  }
  void Rank(std::size_t count) {
    std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count),
              [this](int a, int b) { return Better(a, b); });
  }
  std::vector<std::vector<control::TrialMetrics>> Fly(const std::vector<const control::WaypointList*>& l, int count,
                                                      int first_trial) const {
    return FlyOverBand(l, request, cal, count, request.smoothness_weight_m_per_deg, first_trial);
  }

  // The first round: each list's flights, taken from those already flown where it is one of
  // them (the same trials and seeds: the same flights), the others flown in one batch.
  void FirstRound(const Flown& early) {
    flown.assign(lists.size(), {});
    std::vector<const control::WaypointList*> rest;
    std::vector<std::size_t> rest_at;
    for (std::size_t k = 0; k < lists.size(); ++k) {
      std::size_t e = 0;
      while (e < early.lists.size() && !SameWaypoints(early.lists[e], lists[k])) ++e;
      if (e < early.lists.size()) {
        flown[k] = early.metrics[e];
      } else {
        rest.push_back(&lists[k]);
        rest_at.push_back(k);
      }
    }
    if (!rest.empty()) {
      std::vector<std::vector<control::TrialMetrics>> more = Fly(rest, trials, 0);
      for (std::size_t r = 0; r < rest.size(); ++r) flown[rest_at[r]] = std::move(more[r]);
    }
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      summary.candidates.push_back(Summarise(k));
      order.push_back(static_cast<int>(k));
    }
    Rank(order.size());
  }

  // The local search: the leader's neighbours fly the first round's trials, and the search steps
  // to the best of them only where it beats the leader by more than the pairing's noise
  // (search_step_standard_errors of the paired difference); the others are listed, never chosen
  // (each candidate more is one more chance that a lucky first round displaces a finalist).
  void Search() {
    const double z = request.options.search_step_standard_errors;
    std::size_t leader = static_cast<std::size_t>(order.front());
    for (int round = 0; round < request.options.search_rounds; ++round) {
      const std::size_t first_new = candidates.size();
      std::vector<Candidate> around = LeaderNeighbours(request, predictor, candidates[leader]);
      // A neighbour that flies a plan already flown is dropped, its name not kept: the search
      // only revisits it (the optimised plan's neighbours are each other's).
      const std::vector<std::vector<std::string>> listed = same_as;
      BuildCandidates(request, cal, around, lists, same_as);
      std::copy(listed.begin(), listed.end(), same_as.begin());
      std::vector<const control::WaypointList*> fresh;
      for (std::size_t k = first_new; k < lists.size(); ++k) fresh.push_back(&lists[k]);
      std::vector<std::vector<control::TrialMetrics>> more;
      if (!fresh.empty()) more = Fly(fresh, trials, 0);
      for (std::size_t r = 0; r < around.size(); ++r) {
        candidates.push_back(std::move(around[r]));
        flown.push_back(std::move(more[r]));
        summary.candidates.push_back(Summarise(candidates.size() - 1));
      }
      // Of those that beat the leader, the one that completed the most trials, then the lowest
      // paired difference (the verification's own order).
      std::size_t step = leader;
      double step_difference = 0.0;
      for (std::size_t k = first_new; k < candidates.size(); ++k) {
        const VerifiedCandidate &c = summary.candidates[k], &l = summary.candidates[leader];
        if (c.completion_rate < l.completion_rate) continue;
        const Paired p = Pair(flown[k], flown[leader]);
        if (c.completion_rate == l.completion_rate && !(p.difference + z * p.standard_error < 0.0)) continue;
        const double best_completion = step == leader ? -1.0 : summary.candidates[step].completion_rate;
        if (c.completion_rate > best_completion ||
            (c.completion_rate == best_completion && p.difference < step_difference)) {
          step = k;
          step_difference = p.difference;
        }
      }
      if (step == leader) return;
      leader = step;
      order.push_back(static_cast<int>(step));
      Rank(order.size());
    }
  }

  // The best few fly twice the first round's trials more, and the choice is made on all of a
  // finalist's trials.  The optimised plan is always a finalist when it completed as many trials
  // as the leader: the first round's 12 trials cannot separate plans within a few per cent, and it
  // is the plan the model argues for.  It is still kept only if it measures best on all of them.
  void Finalists() {
    const OptimizerOptions& opt = request.options;
    const int wanted =
        trials < opt.verification_trials ? std::min(opt.long_path_finalists, opt.finalists) : opt.finalists;
    const int finalists = std::min<int>(wanted, static_cast<int>(order.size()));
    if (finalists <= 1) return;
    if (candidates.front().name == "optimized") {
      const auto at = std::find(order.begin(), order.end(), 0);
      if (at - order.begin() >= finalists &&
          summary.candidates[0].completion_rate ==
              summary.candidates[static_cast<std::size_t>(order.front())].completion_rate)
        std::rotate(order.begin() + (finalists - 1), at, at + 1);
    }
    std::vector<const control::WaypointList*> final_lists;
    for (int f = 0; f < finalists; ++f) final_lists.push_back(&lists[static_cast<std::size_t>(order[f])]);
    const auto more = Fly(final_lists, 2 * trials, trials);
    for (int f = 0; f < finalists; ++f) {
      const std::size_t k = static_cast<std::size_t>(order[f]);
      flown[k].insert(flown[k].end(), more[f].begin(), more[f].end());
      summary.candidates[k] = Summarise(k);
    }
    Rank(static_cast<std::size_t>(finalists));
  }
};

// Successive halving with a local search: every candidate flies `trials` trials (those of `early`
// already flown), the search flies round the leader, the best few fly `2 trials` more, and the
// choice is made on all of a finalist's trials (fewer chances to keep a lucky plan).  Fills
// summary.candidates (the search's candidates appended to `candidates` and `lists`) and returns
// the chosen index.
int Verify(const OptimizerRequest& request, const Calibration& cal, const Predictor& predictor,
           std::vector<Candidate>& candidates, std::vector<control::WaypointList>& lists,
           std::vector<std::vector<std::string>>& same_as, int trials, const Flown& early, OptimizerSummary& summary) {
  Verification v{request, cal, predictor, trials, candidates, lists, same_as, summary, {}, {}};
  v.FirstRound(early);
  v.Search();
  v.Finalists();
  if (v.order.size() > 1) {
    summary.runner_up = v.order[1];
    const Paired p = Pair(v.flown[static_cast<std::size_t>(v.order[0])], v.flown[static_cast<std::size_t>(v.order[1])]);
    summary.paired_difference = p.difference;
    summary.paired_standard_error = p.standard_error;
    summary.paired_trials = p.trials;
  }
  return v.order.front();
}

// The prediction the solve and the ranking use: the plant-aware model over the band, or the
// per-plan model calibrated on the plan's own flights (summary.model).
Predictor PredictorOf(const OptimizerRequest& request, const Calibration& cal, const OptimizerSummary& summary) {
  Predictor predictor;
  predictor.controller = request.controller;
  predictor.guard = cal.flight.executor.guard;
  if (cal.plant_aware) {
    predictor.plant_aware = cal.plant_aware;
    predictor.band = &cal.band;
  } else {
    predictor.per_plan = &summary.model;
  }
  return predictor;
}

// The uniform plans' first round of verification flights (their waypoints into early.lists), begun
// while Ipopt solves: they do not depend on the solve (MUMPS on the caller's thread, the flights on
// the others), and whenever they fly they are the same flights bit for bit (each trial's plant and
// seed are its own).  Inside a worker (a campaign's plans made in parallel) or on one thread (an
// MPI rank) they fly when the future is asked, on the caller's thread: the cores are taken.
std::future<std::vector<std::vector<control::TrialMetrics>>> FlyWhileSolving(const OptimizerRequest& request,
                                                                             const Calibration& cal,
                                                                             const std::vector<Candidate>& uniform,
                                                                             int trials, Flown& early) {
  std::vector<Candidate> distinct = uniform;
  std::vector<std::vector<std::string>> same_as;  // recorded again when every candidate is built
  BuildCandidates(request, cal, distinct, early.lists, same_as);
  const bool overlap = !control::InParallelWorker() && control::DefaultThreads() > 1;
  return std::async(overlap ? std::launch::async : std::launch::deferred, [&request, &cal, &early, trials] {
    std::vector<const control::WaypointList*> lists;
    for (const control::WaypointList& l : early.lists) lists.push_back(&l);
    return FlyOverBand(lists, request, cal, trials, request.smoothness_weight_m_per_deg, 0);
  });
}

// The kept plan's record: its legs (for the optimised plan), the verified and the model's
// prediction, the solver's outcome and why the verification kept what it kept.
void Record(const OptimizerRequest& request, const Calibration& cal, const Predictor& predictor, const Solved& solved,
            bool calibrated, const Candidate& best, const VerifiedCandidate& verified, OptimizedPlan& out) {
  const double w = request.smoothness_weight_m_per_deg;
  const OptimizerSummary& summary = out.summary;
  const std::vector<LegGeometry>& legs = *best.legs;
  if (best.legs != &cal.legs) {  // the optimised plan or one of its neighbours
    std::size_t first = 1;  // the leg's first waypoint after its start corner
    for (std::size_t i = 0; i < legs.size(); ++i) {
      const LegObjective o = predictor.Leg(legs[i], best.choices[i], w);
      LegRecord r;
      r.segments = static_cast<int>(best.choices[i].segments);
      r.speed_mps = best.choices[i].speed_mps;
      r.acceptance_radius_m = best.choices[i].acceptance_radius_m;
      // The primitive as flown (BuildWaypoints' rule; near the apex, that of the leg's first sub-leg).
      r.mode = out.waypoints[first].mode;
      r.guarded = out.waypoints[first].guarded;
      r.predicted_cross_track_error_m = o.error_m;
      r.predicted_angular_difference_deg = o.angle_deg;
      out.legs.push_back(r);
      first += static_cast<std::size_t>(r.segments);
    }
  }
  Prediction& p = out.predicted;
  p.cross_track_error_m = verified.cross_track_error_m;
  p.angular_difference_deg = verified.angular_difference_deg;
  p.objective = verified.objective;
  p.trials = verified.trials;
  p.completion_rate = verified.completion_rate;
  p.has_band = true;
  p.band_plants = static_cast<int>(cal.band.size());
  p.band_fraction = request.options.band.fraction;
  p.objective_min = verified.objective_min;
  p.objective_max = verified.objective_max;
  p.completion_min = verified.completion_min;
  if (summary.runner_up >= 0) {
    p.has_paired = true;
    p.paired_against = summary.candidates[static_cast<std::size_t>(summary.runner_up)].name;
    p.paired_difference = summary.paired_difference;
    p.paired_standard_error = summary.paired_standard_error;
    p.paired_trials = summary.paired_trials;
  }
  if (calibrated) {
    const PredictionModel::Totals t = predictor.Plan(legs, best.choices, w);
    p.has_model = true;
    p.model_cross_track_error_m = t.error_m;
    p.model_angular_difference_deg = t.angle_deg;
    p.model_objective = t.objective;
  }
  out.solver.status = solved.ipopt.status;
  out.solver.iterations = solved.ipopt.iterations;
  out.solver.objective = solved.ipopt.objective;
  if (summary.fell_back) {
    out.solver.message = summary.message;
  } else if (best.name != "optimized") {
    std::ostringstream os;
    os.precision(4);
    os << "verification kept " << best.name << " (flown J " << verified.objective << ") over the optimised plan (flown J "
       << summary.candidates[0].objective << ")";
    out.solver.message = os.str();
  }
}

// The Pareto front, each point solved and flown like the plan itself.
std::vector<ParetoPoint> ParetoFront(const OptimizerRequest& request, const Calibration& cal, const Predictor& predictor,
                                     const std::vector<LegGeometry>& legs, int trials) {
  std::vector<ParetoPoint> front;
  for (double pw : request.pareto_weights) {
    const Solved s = Solve(predictor, legs, pw, request);
    ParetoPoint point;
    point.smoothness_weight_m_per_deg = pw;
    if (!s.ipopt.succeeded) continue;
    const control::WaypointList wl = BuildWaypoints(legs, s.rounded, request.controller,
                                                    request.acceptance_radius_m, nullptr, cal.flight.executor.guard);
    const PredictionModel::Totals t = predictor.Plan(legs, s.rounded, pw);
    const control::AggregateMetrics a = control::Aggregate(FlyOverBand({&wl}, request, cal, trials, pw, 0).front());
    point.waypoints = static_cast<int>(wl.size());
    point.model_cross_track_error_m = t.error_m;
    point.model_angular_difference_deg = t.angle_deg;
    point.cross_track_error_m = a.cross_track_error_mean_m;
    point.angular_difference_deg = a.angular_difference_mean_deg;
    point.completion_rate = a.completion_rate;
    front.push_back(point);
  }
  return front;
}

}  // namespace
}  // namespace internal

OptimizedPlan OptimizeReference(const OptimizerRequest& request) {
  using namespace internal;
  const OptimizerOptions& opt = request.options;
  OptimizedPlan out;
  OptimizerSummary& summary = out.summary;

  // 1. Calibration.
  auto t0 = Clock::now();
  const Calibration cal = CalibratePrediction(request);
  summary.legs = static_cast<int>(cal.legs.size());
  double nominal_duration_s = 0.0;
  for (const auto& leg : cal.legs) nominal_duration_s += leg.length_m / request.speed_mps;
  summary.calibration_flights = cal.flights;
  summary.calibration_observations = cal.observations;
  summary.model = cal.model;
  summary.model_source = cal.model_source;
  summary.model_note = cal.model_note;
  summary.calibration_time_s = Seconds(t0);
  Predictor predictor = PredictorOf(request, cal, summary);
  // With the plant-aware model the composite may fly any leg by either primitive: the model says
  // what the apex costs in this plant (the kinematic plant's trap, or none), not a fixed rule.
  std::vector<LegGeometry> optimised_legs = cal.legs;
  if (cal.plant_aware && request.controller == control::ControllerKind::kComposite)
    for (LegGeometry& leg : optimised_legs) leg.velocity_allowed = true;
  predictor.Prepare(cal.legs);
  predictor.Prepare(optimised_legs);

  const int trials = std::clamp(static_cast<int>(opt.verification_budget_s / std::max(nominal_duration_s, 1e-3)),
                                opt.min_verification_trials, opt.verification_trials);
  const std::vector<Candidate> uniform = UniformCandidates(request, cal, predictor);
  Flown early;
  auto early_flights = FlyWhileSolving(request, cal, uniform, trials, early);

  // 2. The solve.
  t0 = Clock::now();
  Solved solved;
  const bool calibrated = cal.plant_aware || cal.observations > 0;
  if (calibrated) {
    solved = Solve(predictor, optimised_legs, request.smoothness_weight_m_per_deg, request);
  } else {
    solved.ipopt.status = "not_run";
    solved.ipopt.message = "no calibration flight finished a leg";
  }
  summary.ipopt_status = solved.ipopt.status;
  summary.ipopt_iterations = solved.ipopt.iterations;
  summary.relaxed_objective = solved.ipopt.objective;
  summary.rounded_objective = solved.rounded_objective;
  summary.solve_time_s = Seconds(t0);

  // 3. Verification: the optimised plan and the uniform plans the model ranks highest.
  t0 = Clock::now();
  const bool optimised = calibrated && solved.ipopt.succeeded;
  std::vector<Candidate> candidates = Candidates(request, predictor, optimised_legs, solved, optimised, uniform);
  std::vector<control::WaypointList> waypoint_lists;
  std::vector<std::vector<std::string>> same_as;
  BuildCandidates(request, cal, candidates, waypoint_lists, same_as);
  early.metrics = early_flights.get();
  const int chosen = Verify(request, cal, predictor, candidates, waypoint_lists, same_as, trials, early, summary);
  summary.chosen = chosen;
  summary.verification_time_s = Seconds(t0);
  if (!optimised) {
    summary.fell_back = true;
    summary.message = (calibrated ? "Ipopt ended " + solved.ipopt.status +
                                        (solved.ipopt.message.empty() ? "" : " (" + solved.ipopt.message + ")")
                                  : solved.ipopt.message) +
                      "; kept the best verified uniform plan, " + candidates[chosen].name;
  }

  // The plan.
  out.waypoints = waypoint_lists[chosen];
  out.selected = candidates[chosen].name;
  Record(request, cal, predictor, solved, calibrated, candidates[chosen], summary.candidates[chosen], out);
  if (calibrated) out.pareto = ParetoFront(request, cal, predictor, optimised_legs, trials);
  return out;
}

}  // namespace tetherplan::planner
