// `tetherplan bench --suite safety`: every plan judged the way a user meets it — the plan made as
// `plan --plant` makes it (for the suite's plant, verified by its own flights), then flown many
// times in that plant and in eleven plants off it by up to 30 % per field, on seeds the planner never
// saw, and judged on the ground truth: collisions over the obstacle scenes, completion over the
// paper's paths and ours.
#include "tetherplan/campaign/safety_suite.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/json_document.hpp"
#include "tetherplan/model/number_text.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/planner.hpp"

namespace tetherplan::campaign {

using model::Fixed;

namespace {

using Json = nlohmann::ordered_json;

// The judging flights' seeds: apart from the planner's (safety, verification, calibration).
constexpr std::uint64_t kJudgeStream = 0x6a756400;  // "jud"

struct Case {
  std::string mission, spacing;
  bool obstacles = false;
  bool planned = false;
  std::string refusal;  // exit 4's message when no plan passed its verification
  planner::Plan plan;
};

struct Tally {
  int flights = 0, completed = 0, collisions = 0, stuck = 0, timeout = 0, fault = 0;
  double uav_min = std::numeric_limits<double>::infinity(), tether_min = std::numeric_limits<double>::infinity();
  std::string first_collision;
};

Tally Fly(const Case& c, const model::PlantParams& plant, const model::PlantParams& told, int trials,
          std::uint64_t seed) {
  // The executor is configured for the plant the plan was made for, not the one it meets.
  planner::FlightBatch batch;
  batch.plans.push_back({&c.plan.waypoints, c.plan.controller, nullptr, 0.0, &c.plan.scene});
  batch.plants = {plant};
  batch.told = told;
  batch.flights = planner::TrialsOverBand(0, 1, trials, seed, kJudgeStream);
  const std::vector<planner::FlownFlight> flown = planner::FlyBatch(batch);
  std::vector<planner::FlightSafety> safety;
  std::vector<control::TrialStatus> status;
  for (const planner::FlownFlight& f : flown) {
    safety.push_back(f.safety);
    status.push_back(f.record.status);
  }
  Tally tally;
  for (int t = 0; t < trials; ++t) {
    ++tally.flights;
    switch (status[t]) {
      case control::TrialStatus::kCompleted:
        ++tally.completed;
        break;
      case control::TrialStatus::kCollision:
        ++tally.collisions;
        break;
      case control::TrialStatus::kStuck:
        ++tally.stuck;
        break;
      case control::TrialStatus::kTimeout:
        ++tally.timeout;
        break;
      case control::TrialStatus::kFault:
        ++tally.fault;
        break;
    }
    if (safety[t].collided && tally.first_collision.empty())
      tally.first_collision = "flight " + std::to_string(t) + ": " + safety[t].Describe();
    tally.uav_min = std::min(tally.uav_min, safety[t].uav_clearance_m);
    tally.tether_min = std::min(tally.tether_min, safety[t].tether_clearance_m);
  }
  return tally;
}

std::string Percent(int part, int whole) { return whole > 0 ? Fixed(100.0 * part / whole, 2) : std::string("-"); }

// The plans, made as `tetherplan plan --plant` makes them for the suite's plant (the default, or
// bench --plant: a plan for the dynamic plant is verified by its 200 safety flights over the
// dynamic band): every safety mission optimised and at 0.5 m, and the obstacle-free missions
// optimised (path 2 also with planning auto).
std::vector<Case> SafetyCases(std::uint64_t seed, const model::PlantParams& plant) {
  std::vector<Case> cases;
  auto add = [&](const SuiteMission& m, const std::string& spacing, bool obstacles) {
    Case c;
    c.mission = m.name;
    c.spacing = spacing;
    c.obstacles = obstacles;
    planner::PlanRequest r = MissionRequest(m, seed);
    r.plant = plant;
    r.spacing = planner::ParseSpacingSpec(spacing);
    try {
      c.plan = planner::MakePlan(r).plan;
      c.planned = true;
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::kNoPlan) throw;
      c.refusal = e.what();
    }
    cases.push_back(std::move(c));
  };
  for (const SuiteMission& m : SafetyMissions())
    for (const char* spacing : {"optimized", "uniform:0.5"}) add(m, spacing, true);
  for (const SuiteMission& m : OptimizerMissions()) {
    if (!m.scene.obstacles.empty()) continue;  // the box is the first safety mission
    add(m, "optimized", false);
    if (m.name == "path2") {  // the paper's path 2 also as `plan` makes it by default
      SuiteMission automatic = m;
      automatic.name = "path2_auto";
      automatic.planning = planner::PlanningMode::kAuto;
      add(automatic, "optimized", false);
    }
  }
  return cases;
}

// A plan's flights in the plants off the default one, summed.
Tally OffPlants(const std::vector<Tally>& tallies, const std::vector<SuitePlant>& plants) {
  Tally off;
  off.uav_min = off.tether_min = std::numeric_limits<double>::infinity();
  for (std::size_t p = 1; p < plants.size(); ++p) {
    const Tally& t = tallies[p];
    off.flights += t.flights;
    off.completed += t.completed;
    off.collisions += t.collisions;
    off.stuck += t.stuck;
    off.timeout += t.timeout;
    off.fault += t.fault;
    off.uav_min = std::min(off.uav_min, t.uav_min);
    off.tether_min = std::min(off.tether_min, t.tether_min);
    if (off.first_collision.empty() && !t.first_collision.empty())
      off.first_collision = plants[p].name + " " + t.first_collision;
  }
  return off;
}

// One plan's result: what was planned, its flights in the default plant and off it.
Json CaseJson(const Case& c, const Tally& def, const Tally& off, double uav, double tether) {
  Json r;
  r["mission"] = c.mission;
  r["spacing"] = c.spacing;
  r["obstacles"] = c.obstacles;
  r["planned"] = c.planned;
  if (!c.planned) r["refusal"] = c.refusal;
  if (c.planned) {
    r["waypoints"] = c.plan.waypoints.size();
    r["safety_rounds"] = c.plan.safety.rounds;
    Json m = Json::array();
    for (const planner::LegSafety& l : c.plan.safety.legs) m.push_back(l.margin_m);
    r["margins_m"] = m;
  }
  r["default"] = {{"flights", def.flights},
                  {"completed", def.completed},
                  {"collisions", def.collisions},
                  {"stuck", def.stuck},
                  {"timeout", def.timeout}};
  r["off_plants"] = {{"flights", off.flights},
                     {"completed", off.completed},
                     {"collisions", off.collisions},
                     {"stuck", off.stuck},
                     {"timeout", off.timeout}};
  r["uav_clearance_min_m"] = model::NumberOrNull(uav);
  r["tether_clearance_min_m"] = model::NumberOrNull(tether);
  if (!def.first_collision.empty() || !off.first_collision.empty())
    r["first_collision"] = def.first_collision.empty() ? off.first_collision : "default " + def.first_collision;
  return r;
}

// One plan's CSV lines, a plant each.
std::string CaseCsv(const Case& c, const std::vector<Tally>& tallies, const std::vector<SuitePlant>& plants) {
  std::string csv;
  for (std::size_t p = 0; p < plants.size(); ++p) {
    const Tally& t = tallies[p];
    csv += c.mission + "," + c.spacing + "," + plants[p].name + "," + (c.planned ? "true" : "false") + "," +
           std::to_string(t.flights) + "," + std::to_string(t.completed) + "," + std::to_string(t.collisions) + "," +
           std::to_string(t.stuck) + "," + std::to_string(t.timeout) + "," + std::to_string(t.fault) + "," +
           (std::isfinite(t.uav_min) ? Fixed(t.uav_min, 4) : "") + "," +
           (std::isfinite(t.tether_min) ? Fixed(t.tether_min, 4) : "") + "\n";
  }
  return csv;
}

// The summary: the flights of the obstacle scenes and of the obstacle-free missions, in the
// default plant and off it, and the plans refused.
void WriteSummary(const Tally& obstacle_default, const Tally& obstacle_off, const Tally& paths_default,
                  const Tally& paths_off, int refused, std::size_t cases, std::ostringstream& md, Json& doc) {
  auto line = [&](const char* what, const Tally& t) {
    md << "- " << what << ": " << t.flights << " flights, " << t.collisions << " collisions, " << t.completed
       << " completed (" << Percent(t.completed, t.flights) << " %), " << t.stuck << " stuck, " << t.timeout
       << " timed out\n";
  };
  md << "\n## Summary\n\n";
  line("obstacle scenes, default plant", obstacle_default);
  line("obstacle scenes, plants off by up to 30 %", obstacle_off);
  line("obstacle-free missions, default plant", paths_default);
  line("obstacle-free missions, plants off by up to 30 %", paths_off);
  md << "- plans refused (exit 4: none passed its verification): " << refused << " of " << cases << "\n";
  auto summary = [](const Tally& t) {
    return Json{{"flights", t.flights},
                {"completed", t.completed},
                {"collisions", t.collisions},
                {"stuck", t.stuck},
                {"timeout", t.timeout}};
  };
  doc["summary"] = {{"obstacle_default", summary(obstacle_default)},
                    {"obstacle_off_plants", summary(obstacle_off)},
                    {"paths_default", summary(paths_default)},
                    {"paths_off_plants", summary(paths_off)},
                    {"refused", refused}};
}

}  // namespace

SuiteReport RunSafetySuite(const SuiteOptions& o) {
  o.Validate();
  planner::ConfigureOmpl(o.seed);  // before any OMPL use: the detours are reproducible
  const std::vector<SuitePlant> plants = SafetyPlants(o.plant);

  const std::vector<Case> cases = SafetyCases(o.seed, o.plant);

  // Every plan in every plant.
  std::vector<std::vector<Tally>> tallies(cases.size(), std::vector<Tally>(plants.size()));
  const auto& progress = o.progress;
  const int jobs = static_cast<int>(cases.size() * plants.size());
  int done = 0;
  for (std::size_t k = 0; k < cases.size(); ++k)
    for (std::size_t p = 0; p < plants.size(); ++p) {
      if (cases[k].planned)
        tallies[k][p] = Fly(cases[k], plants[p].params, o.plant, o.trials, model::DeriveSeed(o.seed, 1000 * k + p));
      if (progress) progress(++done, jobs);
    }

  Json doc;
  doc["suite"] = "safety";
  doc["flights_per_plan_and_plant"] = o.trials;
  doc["seed"] = o.seed;
  if (!o.plant_file.empty()) doc["plant"] = {{"file", o.plant_file}, {"model", model::ToString(o.plant.model)}};
  doc["plants"] = Json::array();
  for (const SuitePlant& p : plants) doc["plants"].push_back({{"name", p.name}, {"description", p.description}});
  doc["results"] = Json::array();
  std::string csv =
      "mission,spacing,plant,planned,flights,completed,collisions,stuck,timeout,fault,uav_clearance_min_m,"
      "tether_clearance_min_m\n";
  std::ostringstream md;
  md << "# tetherplan bench --suite safety\n\n"
     << o.trials << " flights per plan and plant, seed " << o.seed
     << "; each plan made by `plan` for "
     << (o.plant_file.empty() ? std::string("the default plant") : "the plant " + PlantLabel(o))
     << " (verified by its own 200 flights over its band), then "
        "judged on the ground truth in "
     << (o.plant_file.empty() ? std::string("the default plant") : "the judging plant " + PlantLabel(o))
     << " (the `default` column) and in " << plants.size() - 1
     << " plants off it by up to 30 % per field, on seeds the planner never saw.\n\n"
     << "| mission | spacing | plan | safety margins (m) | default: done / collided | off plants: done / collided | "
        "least clearance UAV / tether (m) |\n|---|---|---|---|---|---|---|\n";
  Tally obstacle_default, obstacle_off, paths_default, paths_off;
  int refused = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const Tally def = tallies[k][0], off = OffPlants(tallies[k], plants);
    csv += CaseCsv(c, tallies[k], plants);
    Tally& sum_def = c.obstacles ? obstacle_default : paths_default;
    Tally& sum_off = c.obstacles ? obstacle_off : paths_off;
    for (auto [sum, t] : {std::pair<Tally*, const Tally*>{&sum_def, &def}, {&sum_off, &off}}) {
      sum->flights += t->flights;
      sum->completed += t->completed;
      sum->collisions += t->collisions;
      sum->stuck += t->stuck;
      sum->timeout += t->timeout;
    }
    refused += c.planned ? 0 : 1;
    std::string margins;
    if (c.planned)
      for (const planner::LegSafety& l : c.plan.safety.legs)
        margins += (margins.empty() ? "" : " ") + Fixed(l.margin_m, 2);
    const double uav = std::min(def.uav_min, off.uav_min), tether = std::min(def.tether_min, off.tether_min);
    md << "| " << c.mission << " | " << c.spacing << " | "
       << (c.planned
               ? std::to_string(c.plan.waypoints.size()) + " waypoints, plan " + std::to_string(c.plan.safety.rounds)
               : std::string("refused (exit 4)"))
       << " | " << margins << " | " << Percent(def.completed, def.flights) << " % / " << def.collisions << " | "
       << Percent(off.completed, off.flights) << " % / " << off.collisions << " | "
       << (std::isfinite(uav) ? Fixed(uav, 3) + " / " + Fixed(tether, 3) : std::string("-")) << " |\n";
    doc["results"].push_back(CaseJson(c, def, off, uav, tether));
  }
  WriteSummary(obstacle_default, obstacle_off, paths_default, paths_off, refused, cases.size(), md, doc);
  return SuiteReport{csv, doc.dump(2) + "\n", md.str(), {}, ""};
}

}  // namespace tetherplan::campaign
