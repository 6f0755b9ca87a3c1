#include "tetherplan/planner/tuning.hpp"

#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <sstream>

#include "tetherplan/control/metrics.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/spacing.hpp"

namespace tetherplan::planner {

std::string TuningRequest::Validate() const {
  std::ostringstream os;
  if (paths.empty())
    os << "tune needs at least one training path";
  else if (!(std::isfinite(interval_m) && interval_m >= 0.05))
    os << "interval " << interval_m << " m must be >= 0.05";
  else if (training_trials < 1 || training_trials > 1000)
    os << "--trials " << training_trials << " must be within [1, 1000]";
  else if (evaluation_trials < 1 || evaluation_trials > 10000)
    os << "--evaluation-trials " << evaluation_trials << " must be within [1, 10000]";
  else if (max_evaluations < 1 || max_evaluations > 100000)
    os << "--evaluations " << max_evaluations << " must be within [1, 100000]";
  else if (!(std::isfinite(smoothness_weight_m_per_deg) && smoothness_weight_m_per_deg > 0.0))
    os << "smoothness weight " << smoothness_weight_m_per_deg << " must be finite and > 0";
  if (os.tellp() != 0) return os.str();
  const std::string b = band.Validate();
  return b.empty() ? plant.Validate() : b;
}

std::string TuningResult::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << "tune: " << algorithm << " " << status << " after " << evaluations << " evaluations\n";
  for (const auto& p : parameters)
    os << "tune:   " << p.name << ": " << p.initial << " -> " << p.tuned << " (within [" << p.lower << ", " << p.upper
       << "])\n";
  os << "tune: training seeds   J " << training_initial.objective << " -> " << training_tuned.objective
     << ", completed " << training_initial.completion_rate * 100 << " % -> " << training_tuned.completion_rate * 100
     << " %\n";
  os << "tune: held-apart seeds J " << evaluation_initial.objective << " -> " << evaluation_tuned.objective
     << ", completed " << evaluation_initial.completion_rate * 100 << " % -> "
     << evaluation_tuned.completion_rate * 100 << " %; gain " << evaluation_gain << " +- " << evaluation_gain_se
     << " (1 SE): " << (wins_on_evaluation ? "the tuned values win" : "no significant win") << "\n";
  return os.str();
}

namespace {

// The parameters a controller has, each with its bounds; Apply writes a point into the options.
struct Space {
  std::vector<TunedParameter> parameters;

  void Apply(const std::vector<double>& x, control::ExecutorOptions& e, double& speed, double& radius) const {
    for (std::size_t k = 0; k < parameters.size(); ++k) {
      const std::string& n = parameters[k].name;
      const double v = x[k];
      if (n == "position.kp_length") e.position.kp.length = v;
      if (n == "position.kp_angles") e.position.kp.elevation = e.position.kp.azimuth = v;
      if (n == "position.kd") e.position.kd = {v, v, v};
      if (n == "guard.lookahead_m") e.guard.lookahead_m = v;
      if (n == "guard.enter_elevation_deg") {
        e.guard.enter_elevation_deg = v;
        e.guard.exit_elevation_deg = v - 5.0;  // the default's 5 deg of hysteresis
      }
      if (n == "speed_mps") speed = v;
      if (n == "acceptance_radius_m") radius = v;
    }
  }
};

Space SpaceFor(control::ControllerKind c, const control::ExecutorOptions& e, double speed, double radius,
               bool plan_settings) {
  Space s;
  auto add = [&](const char* name, double lo, double hi, double initial) {
    s.parameters.push_back({name, lo, hi, initial, initial});
  };
  if (c != control::ControllerKind::kVelocity) {
    add("position.kp_length", 0.3, 3.0, e.position.kp.length);
    add("position.kp_angles", 0.3, 3.0, e.position.kp.elevation);
    add("position.kd", 0.0, 0.6, e.position.kd.length);
  }
  if (c == control::ControllerKind::kComposite) {
    add("guard.lookahead_m", 0.0, 1.5, e.guard.lookahead_m);
    add("guard.enter_elevation_deg", 65.0, 84.0, e.guard.enter_elevation_deg);
  }
  if (plan_settings) {
    if (c != control::ControllerKind::kPosition) add("speed_mps", 0.15, 0.6, speed);
    add("acceptance_radius_m", 0.2, 0.8, radius);
  }
  return s;
}

struct Context {
  const TuningRequest* request;
  const Space* space;
  std::vector<model::Polyline> references;  // the training paths' uniform waypoints
  std::vector<model::PlantParams> band;
  int evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
};

TuningScore Score(const TuningRequest& r, const Space& space, const std::vector<double>& x,
                  const std::vector<model::Polyline>& waypoints, const std::vector<model::PlantParams>& band,
                  int trials, std::uint64_t seed) {
  control::FlightOptions flight;
  flight.executor.controller = r.controller;
  double speed = 0.3, radius = 0.4;
  space.Apply(x, flight.executor, speed, radius);
  // Every training path's waypoints, flown `trials` times: trial t of path p in plant t mod |band|
  // on DeriveSeed(seed, p * trials + t).
  std::vector<control::WaypointList> lists(r.paths.size());
  FlightBatch batch;
  for (std::size_t p = 0; p < r.paths.size(); ++p) {
    control::WaypointList& list = lists[p];
    for (const auto& q : waypoints[p]) {
      control::Waypoint w;
      w.position = q;
      w.speed_mps = speed;
      w.acceptance_radius_m = radius;
      w.mode = r.controller == control::ControllerKind::kPosition ? control::Primitive::kPosition
                                                                   : control::Primitive::kVelocity;
      list.push_back(w);
    }
    if (r.controller == control::ControllerKind::kComposite)
      for (std::size_t k = 1; k < list.size(); ++k)
        if (control::LegNearApex(list[k - 1].position, list[k].position, flight.executor.guard))
          list[k].mode = control::Primitive::kPosition;
    if (list.size() > 1) list[0].mode = list[1].mode;
    batch.plans.push_back({&list, r.controller, &r.paths[p], r.smoothness_weight_m_per_deg});
    const std::vector<BatchFlight> flights = TrialsOverBand(static_cast<int>(p), static_cast<int>(band.size()), trials,
                                                            seed, static_cast<std::uint64_t>(p) * trials);
    batch.flights.insert(batch.flights.end(), flights.begin(), flights.end());
  }
  batch.plants = band;
  batch.told = r.plant;
  batch.options = flight;
  const std::vector<control::TrialMetrics> metrics = MetricsOf(FlyBatch(batch));
  const control::AggregateMetrics a = control::Aggregate(metrics);
  TuningScore score{a.objective + (1.0 - a.completion_rate), a.completion_rate, {}};
  for (const auto& m : metrics) score.per_trial.push_back(m.objective + (m.completed ? 0.0 : 1.0));
  return score;
}

double Objective(unsigned n, const double* x, double*, void* data) {
  auto* c = static_cast<Context*>(data);
  std::vector<double> v(x, x + n);
  for (double e : v)
    if (!std::isfinite(e)) return std::numeric_limits<double>::max();
  ++c->evaluations;
  const TuningScore s =
      Score(*c->request, *c->space, v, c->references, c->band, c->request->training_trials,
            model::DeriveSeed(c->request->seed, 1));
  if (s.objective < c->best) {
    c->best = s.objective;
    c->best_x = v;
  }
  return s.objective;
}

const char* ResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "SUCCESS";
    case nlopt::STOPVAL_REACHED:
      return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED:
      return "FTOL_REACHED";
    case nlopt::XTOL_REACHED:
      return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED:
      return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED:
      return "MAXTIME_REACHED";
    default:
      return "FAILURE";
  }
}

}  // namespace

TuningResult TuneController(const TuningRequest& request) {
  const std::string why = request.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, "tune: " + why);
  const control::ExecutorOptions defaults;
  const Space space = SpaceFor(request.controller, defaults, 0.3, 0.4, request.tune_plan_settings);
  Context c;
  c.request = &request;
  c.space = &space;
  for (const auto& p : request.paths) c.references.push_back(UniformSpacing(p, request.interval_m));
  model::PlantBandOptions band = request.band;
  band.seed = request.seed;
  c.band = model::PlantBand(request.plant, band);
  std::vector<double> x0, lo, hi;
  for (const auto& p : space.parameters) {
    x0.push_back(p.initial);
    lo.push_back(p.lower);
    hi.push_back(p.upper);
  }
  TuningResult out;
  out.algorithm = "LN_SBPLX";
  std::vector<double> x = x0;
  double value = 0.0;
  try {
    nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(x.size()));
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(Objective, &c);
    opt.set_maxeval(request.max_evaluations);
    opt.set_xtol_rel(1e-3);
    out.status = ResultName(opt.optimize(x, value));
  } catch (const nlopt::roundoff_limited&) {
    out.status = "ROUNDOFF_LIMITED";
  } catch (const std::exception& e) {
    out.status = std::string("FAILURE (") + e.what() + ")";
  }
  // The best point NLopt evaluated, whatever it returned (never a NaN: only finite points score).
  if (!c.best_x.empty()) x = c.best_x;
  else x = x0;
  out.evaluations = c.evaluations;
  out.parameters = space.parameters;
  for (std::size_t k = 0; k < x.size(); ++k) out.parameters[k].tuned = x[k];
  const std::uint64_t train = model::DeriveSeed(request.seed, 1), held = model::DeriveSeed(request.seed, 2);
  out.training_initial = Score(request, space, x0, c.references, c.band, request.training_trials, train);
  out.training_tuned = Score(request, space, x, c.references, c.band, request.training_trials, train);
  out.evaluation_initial = Score(request, space, x0, c.references, c.band, request.evaluation_trials, held);
  out.evaluation_tuned = Score(request, space, x, c.references, c.band, request.evaluation_trials, held);
  const std::size_t n = out.evaluation_tuned.per_trial.size();
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = out.evaluation_initial.per_trial[k] - out.evaluation_tuned.per_trial[k];
    sum += d;
    sum2 += d * d;
  }
  out.evaluation_gain = sum / static_cast<double>(n);
  const double var = n > 1 ? (sum2 - sum * sum / static_cast<double>(n)) / static_cast<double>(n - 1) : 0.0;
  out.evaluation_gain_se = std::sqrt(std::max(var, 0.0) / static_cast<double>(n));
  out.wins_on_evaluation = out.evaluation_gain > 2.0 * out.evaluation_gain_se &&
                           out.evaluation_tuned.completion_rate >= out.evaluation_initial.completion_rate;
  out.tuned = defaults;
  out.tuned.controller = request.controller;
  space.Apply(x, out.tuned, out.tuned_speed_mps, out.tuned_acceptance_radius_m);
  return out;
}

}  // namespace tetherplan::planner
