// `tetherplan bench --suite optimizer`: the optimised plan proven in flight against the fifteen
// plans a user could pick (the paper's five densities with position, velocity or composite
// control), on eight missions and in four plants.  The fifteen are chosen in hindsight in the
// judging plant on selection seeds and measured with the optimised plan on evaluation seeds; the
// optimiser itself only ever saw the suite's plant (`default`: bench --plant, or the model's) and
// its band, and planned for it as `plan --plant` does.
#include "tetherplan/campaign/optimizer_suite.hpp"

#include <algorithm>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/number_text.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::campaign {

using model::Fixed;

namespace {

struct Candidate {
  std::string name;  // "optimized" or "position/0.5" ...
  planner::Plan plan;
  planner::OptimizerSummary optimizer;  // the optimised plan's
};

struct Cell {  // one candidate in one plant
  control::AggregateMetrics selection, evaluation;
};

std::string CandidateName(control::ControllerKind c, double h) {
  return std::string(control::ToString(c)) + "/" + Fixed(h, 1);
}

// The sixteen plans of a mission: the fifteen uniform ones on one reference (OMPL's generator is
// seeded once per process and moves on with every detour, so planning each plan's detour anew
// would compare different paths) and the optimised one.
std::vector<Candidate> MissionCandidates(const SuiteMission& m, const model::PlantParams& plant, std::uint64_t seed,
                                         const std::function<void(const std::string&)>& log) {
  std::vector<Candidate> out;
  planner::PlanRequest base = MissionRequest(m, seed);
  // Planned for the suite's plant (its `default`), as `plan --plant` plans: its band, its limits.
  base.plant = plant;
  base.optimizer.bounds.max_speed_mps = plant.max_length_rate_mps;
  // One reference for all sixteen plans: OMPL's generator is seeded once per process and moves
  // on with every detour, so planning each plan's detour anew would compare different paths.
  {
    planner::PlanRequest r = base;
    r.spacing.kind = planner::SpacingSpec::Kind::kUniform;
    r.spacing.interval_m = 1.0;
    base.path = planner::MakePlan(r).plan.reference;
    base.planning = planner::PlanningMode::kOff;  // the reference is already valid in the scene
  }
  // The reference was planned with its tracking margins and verified in flight (safety_verification.hpp); the
  // sixteen plans on it are compared on the judging flights, not re-verified one by one.
  base.safety.trials = 0;
  for (control::ControllerKind c :
       {control::ControllerKind::kPosition, control::ControllerKind::kVelocity, control::ControllerKind::kComposite})
    for (double h : PaperIntervals()) {
      planner::PlanRequest r = base;
      r.controller = c;
      r.spacing.kind = planner::SpacingSpec::Kind::kUniform;
      r.spacing.interval_m = h;
      out.push_back({CandidateName(c, h), planner::MakePlan(r).plan, {}});
    }
  planner::PlanRequest r = base;
  r.controller = control::ControllerKind::kComposite;
  const planner::PlanResult optimized = planner::MakePlan(r);
  out.push_back({"optimized", optimized.plan, optimized.optimizer});
  if (log) log(m.name + ": optimised (" + optimized.plan.selected + ", " + std::to_string(optimized.plan.waypoints.size()) + " waypoints)");
  return out;
}

// Every flight: mission x plant x candidate x (selection + evaluation) trials, in fixed slots.
std::vector<control::TrialMetrics> FlyCandidates(const model::PlantParams& told,
                                                 const std::vector<SuiteMission>& missions,
                                                 const std::vector<SuitePlant>& plants,
                                                 const std::vector<std::vector<Candidate>>& plans, int trials,
                                                 std::uint64_t base_seed, const std::function<void(int, int)>& progress) {
  const int per_mission = static_cast<int>(plans.front().size());
  const int sets = 2;
  const int jobs = static_cast<int>(missions.size() * plants.size()) * per_mission * sets * trials;
  const std::uint64_t selection_seed = model::DeriveSeed(base_seed, 0x73656c),
                      evaluation_seed = model::DeriveSeed(base_seed, 0x6576616c);
  planner::FlightBatch batch;  // the executor configured for the suite's plant (its `default`)
  batch.told = told;
  // Judged against the mission's scene as `simulate` judges it: a contact ends the trial.
  for (std::size_t m = 0; m < missions.size(); ++m)
    for (const auto& candidate : plans[m]) {
      const planner::Plan& plan = candidate.plan;
      batch.plans.push_back(
          {&plan.waypoints, plan.controller, &plan.reference, plan.smoothness_weight_m_per_deg, &missions[m].scene});
    }
  for (const auto& p : plants) batch.plants.push_back(p.params);
  for (int job = 0; job < jobs; ++job) {
    int rest = job;
    const int t = rest % trials;
    rest /= trials;
    const int set = rest % sets;
    rest /= sets;
    const int k = rest % per_mission;
    rest /= per_mission;
    const int p = rest % static_cast<int>(plants.size());
    const int m = rest / static_cast<int>(plants.size());
    // Common random numbers: trial t of a set has the same seed for every candidate.
    const std::uint64_t seed = model::DeriveSeed(set == 0 ? selection_seed : evaluation_seed,
                                                 static_cast<std::uint64_t>(m * 1000 + p * 100000 + t));
    batch.flights.push_back({m * per_mission + k, p, t, seed});
  }
  batch.progress = progress;
  return planner::MetricsOf(planner::FlyBatch(batch));
}

// The report's tally over every mission and plant.
struct Tally {
  int within = 0, under_median = 0, complete = 0, cells = 0, beats = 0;
  double ratio_sum = 0.0;
};

// One mission in one plant: the optimised plan against the hindsight best of the fifteen (chosen
// on the selection trials), the median and the best on the evaluation seeds; a markdown row, a
// JSON result, a CSV line per plan.  Returns optimised / hindsight best.
double ReportMission(const std::string& mission, const std::string& plant_name, const std::vector<Candidate>& candidates,
                     const std::vector<Cell>& c, Tally& t, std::ostringstream& md, nlohmann::ordered_json& doc,
                     std::string& csv) {
  using Json = nlohmann::ordered_json;
  const int per_mission = static_cast<int>(candidates.size());
  const int optimized_index = per_mission - 1;
  int hindsight = 0;
  for (int k = 1; k < optimized_index; ++k) {
    const auto &a = c[k].selection, &b = c[hindsight].selection;
    if (a.completion_rate > b.completion_rate ||
        (a.completion_rate == b.completion_rate && a.objective < b.objective))
      hindsight = k;
  }
  std::vector<double> eval;
  int oracle = 0;
  for (int k = 0; k < optimized_index; ++k) {
    eval.push_back(c[k].evaluation.objective);
    if (c[k].evaluation.objective < c[oracle].evaluation.objective) oracle = k;
  }
  std::sort(eval.begin(), eval.end());
  const double median = eval[eval.size() / 2];
  const control::AggregateMetrics& o = c[optimized_index].evaluation;
  const double hb = c[hindsight].evaluation.objective;
  const double ratio = o.objective / hb;
  ++t.cells;
  t.within += ratio <= 1.05 ? 1 : 0;
  t.beats += ratio < 1.0 ? 1 : 0;
  t.under_median += o.objective <= median ? 1 : 0;
  t.complete += o.completion_rate == 1.0 ? 1 : 0;
  t.ratio_sum += ratio;
  const Candidate& opt = candidates[optimized_index];
  md << "| " << mission << " | " << opt.plan.selected << " | " << opt.plan.waypoints.size() << " | "
     << Fixed(o.objective, 4) << " | " << Fixed(o.cross_track_error_mean_m, 3) << " | "
     << Fixed(o.angular_difference_mean_deg, 2) << " | " << Fixed(o.completion_rate * 100.0, 0) << " % | "
     << candidates[hindsight].name << " | " << Fixed(hb, 4) << " | " << Fixed(ratio, 3) << " | " << Fixed(median, 4)
     << " | " << candidates[oracle].name << " " << Fixed(c[oracle].evaluation.objective, 4) << " | "
     << Fixed(opt.plan.predicted.objective, 4) << " (" << Fixed(opt.plan.predicted.objective_min, 3) << "-"
     << Fixed(opt.plan.predicted.objective_max, 3) << ") |\n";
  Json r;
  r["mission"] = mission;
  r["plant"] = plant_name;
  r["optimized"] = {{"selected", opt.plan.selected},
                    {"waypoints", opt.plan.waypoints.size()},
                    {"objective", o.objective},
                    {"cross_track_error_m", o.cross_track_error_mean_m},
                    {"angular_difference_deg", o.angular_difference_mean_deg},
                    {"completion", o.completion_rate},
                    {"predicted_objective", opt.plan.predicted.objective},
                    {"model_objective", opt.plan.predicted.model_objective}};
  r["hindsight_best"] = {{"plan", candidates[hindsight].name}, {"objective", hb}};
  r["ratio"] = ratio;
  r["median"] = median;
  r["best_on_evaluation_seeds"] = {{"plan", candidates[oracle].name},
                                   {"objective", c[oracle].evaluation.objective}};
  doc["results"].push_back(r);
  for (int k = 0; k < per_mission; ++k)
    csv += mission + "," + plant_name + "," + candidates[k].name + "," +
           std::to_string(candidates[k].plan.waypoints.size()) + "," + Fixed(c[k].selection.objective, 5) + "," +
           Fixed(c[k].selection.completion_rate, 3) + "," + Fixed(c[k].evaluation.objective, 5) + "," +
           Fixed(c[k].evaluation.cross_track_error_mean_m, 5) + "," +
           Fixed(c[k].evaluation.angular_difference_mean_deg, 4) + "," + Fixed(c[k].evaluation.completion_rate, 3) +
           "\n";
  return ratio;
}

}  // namespace

SuiteReport RunOptimizerSuite(const SuiteOptions& o) {
  o.Validate();
  planner::ConfigureOmpl(o.seed);  // the obstacle mission's detour: before any OMPL use
  const int trials = o.trials;
  const auto& missions = OptimizerMissions();
  const std::vector<SuitePlant> plants = OptimizerPlants(o.plant);

  // The plans: for every mission, the fifteen uniform ones and the optimised one.
  std::vector<std::vector<Candidate>> plans;
  for (const SuiteMission& m : missions) plans.push_back(MissionCandidates(m, o.plant, o.seed, o.log));
  const int per_mission = static_cast<int>(plans.front().size());
  const int sets = 2;
  const std::vector<control::TrialMetrics> metrics = FlyCandidates(o.plant, missions, plants, plans, trials, o.seed, o.progress);

  auto cell = [&](std::size_t m, std::size_t p, int k) {
    Cell c;
    for (int set = 0; set < sets; ++set) {
      const std::size_t first =
          ((((m * plants.size() + p) * per_mission + static_cast<std::size_t>(k)) * sets + set) * trials);
      std::vector<control::TrialMetrics> v(metrics.begin() + static_cast<long>(first),
                                           metrics.begin() + static_cast<long>(first + trials));
      (set == 0 ? c.selection : c.evaluation) = control::Aggregate(v);
    }
    return c;
  };

  using Json = nlohmann::ordered_json;
  Json doc;
  doc["suite"] = "optimizer";
  doc["trials"] = trials;
  doc["seed"] = o.seed;
  if (!o.plant_file.empty()) doc["plant"] = {{"file", o.plant_file}, {"model", model::ToString(o.plant.model)}};
  doc["results"] = Json::array();
  std::ostringstream md;
  md << "# tetherplan bench --suite optimizer\n\n"
     << trials << " selection and " << trials << " evaluation trials per plan and plant, seed " << o.seed
     << ". J = CTE + 0.01 m/deg x angle, means over the evaluation trials. The optimised plan (composite) was "
        "planned for the default plant and its band only; the hindsight best of the fifteen uniform plans was "
        "chosen on the selection trials in the judging plant itself."
     << (o.plant_file.empty() ? std::string() : " The judging plants derive from " + PlantLabel(o) + ".")
     << "\n";
  std::string csv =
      "mission,plant,plan,waypoints,selection_objective,selection_completion,objective,cross_track_error_m,"
      "angular_difference_deg,completion\n";
  Tally tally;
  for (std::size_t p = 0; p < plants.size(); ++p) {
    md << "\n## Plant `" << plants[p].name << "`: " << plants[p].description << "\n\n"
       << "| mission | optimised: kept | waypoints | J | CTE (m) | angle (deg) | done | hindsight best | its J | "
          "optimised / hindsight | median of 15 | best of 15 on these seeds | predicted J (band) |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    double plant_ratio = 0.0;
    for (std::size_t m = 0; m < missions.size(); ++m) {
      std::vector<Cell> c;
      for (int k = 0; k < per_mission; ++k) c.push_back(cell(m, p, k));
      plant_ratio += ReportMission(missions[m].name, plants[p].name, plans[m], c, tally, md, doc, csv);
    }
    md << "\nMean optimised / hindsight best in `" << plants[p].name << "`: "
       << Fixed(plant_ratio / static_cast<double>(missions.size()), 3) << "\n";
  }
  md << "\n## Summary\n\n"
     << "- within 5 % of the hindsight best: " << tally.within << " of " << tally.cells << "\n"
     << "- better than the hindsight best: " << tally.beats << " of " << tally.cells << "\n"
     << "- no worse than the median of the fifteen: " << tally.under_median << " of " << tally.cells << "\n"
     << "- completed every evaluation trial: " << tally.complete << " of " << tally.cells << "\n"
     << "- mean optimised / hindsight best: " << Fixed(tally.ratio_sum / tally.cells, 3) << "\n";
  doc["summary"] = {{"cells", tally.cells},
                    {"within_5_percent", tally.within},
                    {"better_than_hindsight", tally.beats},
                    {"no_worse_than_median", tally.under_median},
                    {"completed_every_trial", tally.complete},
                    {"mean_ratio", tally.ratio_sum / tally.cells}};
  return SuiteReport{csv, doc.dump(2) + "\n", md.str(), {}, ""};
}

}  // namespace tetherplan::campaign
