// `tetherplan simulate PLAN.json`: fly a plan in the simulated plant, N seeded trials.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "output.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/control/metrics_json.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/viewer/flight_files.hpp"
#include "view_command.hpp"

namespace tetherplan::cli {

namespace {

nlohmann::ordered_json SafetyJson(const planner::FlightSafety& s) {
  nlohmann::ordered_json j;
  j["uav_clearance_m"] = NumberOrNull(s.uav_clearance_m);
  j["uav_obstacle"] = s.uav_obstacle;
  j["tether_clearance_m"] = NumberOrNull(s.tether_clearance_m);
  j["tether_obstacle"] = s.tether_obstacle;
  j["ground_clearance_m"] = NumberOrNull(s.ground_clearance_m);
  j["height_margin_m"] = NumberOrNull(s.height_margin_m);
  j["length_margin_m"] = NumberOrNull(s.length_margin_m);
  j["cone_samples"] = s.cone_samples;
  return j;
}

nlohmann::ordered_json TrialJson(const control::TrialMetrics& m, const control::FlightRecord& r,
                                 const planner::FlightSafety& s) {
  nlohmann::ordered_json j;
  j["trial"] = m.trial;
  j["completed"] = m.completed;
  j["status"] = m.status;
  if (!r.fault.empty()) j["fault"] = r.fault;
  control::PutMetrics(j, m);
  j["mode_switches"] = r.switches.size();
  j["degraded_steps"] = r.degraded_steps;
  j["control_steps"] = r.control_steps;
  j["apex_recoveries"] = r.recoveries;
  j["clearance"] = SafetyJson(s);
  if (s.collided)
    j["collision"] = {{"time_s", s.collision_time_s}, {"obstacle", s.collision_obstacle}, {"by", s.collision_by}};
  return j;
}
// The metrics JSON (the contract's): every trial, then the aggregate.
std::string MetricsJson(const SimulateArgs& args, const planner::JudgedFlights& flights) {
  const control::AggregateMetrics agg = control::Aggregate(flights.metrics);
  const planner::FlightSafety& worst = flights.worst;
  nlohmann::ordered_json doc;
  doc["plan"] = args.plan;
  doc["seed"] = args.seed;
  doc["trials"] = nlohmann::ordered_json::array();
  for (std::size_t t = 0; t < flights.records.size(); ++t)
    doc["trials"].push_back(TrialJson(flights.metrics[t], flights.records[t], flights.safety[t]));
  nlohmann::ordered_json& a = doc["aggregate"];
  a["trials"] = agg.trials;
  a["completed"] = agg.completion_rate;
  control::PutMetrics(a, agg);
  a["collisions"] = flights.collisions;
  a["uav_clearance_min_m"] = NumberOrNull(worst.uav_clearance_m);
  a["tether_clearance_min_m"] = NumberOrNull(worst.tether_clearance_m);
  a["ground_clearance_min_m"] = NumberOrNull(worst.ground_clearance_m);
  a["height_margin_min_m"] = NumberOrNull(worst.height_margin_m);
  a["length_margin_min_m"] = NumberOrNull(worst.length_margin_m);
  a["cone_samples"] = worst.cone_samples;
  return doc.dump(2) + "\n";
}

// The summary line, and a line per trial that did not complete.
std::string Summary(const SimulateArgs& args, const planner::Plan& plan, const planner::Scene& scene,
                    const planner::JudgedFlights& flights) {
  const std::vector<control::TrialMetrics>& metrics = flights.metrics;
  const control::AggregateMetrics agg = control::Aggregate(metrics);
  const planner::FlightSafety& worst = flights.worst;
  const int collisions = flights.collisions;
  std::ostringstream summary;
  int completed = 0;
  for (const auto& m : metrics) completed += m.completed ? 1 : 0;
  summary << "simulated " << args.trials << " trial(s) of " << args.plan << " (" << control::ToString(plan.controller)
          << ", " << plan.waypoints.size() << " waypoints): " << completed << " completed; cross-track error mean "
          << Fixed(agg.cross_track_error_mean_m, 3) << " m, max " << Fixed(agg.cross_track_error_max_m, 3)
          << " m; angular difference " << Fixed(agg.angular_difference_mean_deg, 2) << " deg; J "
          << Fixed(agg.objective, 4) << "; time "
          << Fixed(agg.time_s, 2) << " s";
  if (!scene.obstacles.empty())
    summary << "; " << collisions << " collided; clearance min UAV " << Fixed(worst.uav_clearance_m, 3) << " m, tether "
            << Fixed(worst.tether_clearance_m, 3) << " m, ground " << Fixed(worst.ground_clearance_m, 3) << " m";
  else if (collisions > 0)  // the ground: there is always one
    summary << "; " << collisions << " collided; clearance min ground " << Fixed(worst.ground_clearance_m, 3) << " m";
  summary << "\n";
  for (std::size_t t = 0; t < metrics.size(); ++t)
    if (!metrics[t].completed)
      summary << "  trial " << metrics[t].trial << ": " << metrics[t].status << " at " << Fixed(metrics[t].time_s, 2)
              << " s" << (flights.records[t].fault.empty() ? "" : " (" + flights.records[t].fault + ")") << "\n";
  return summary.str();
}

}  // namespace

int RunSimulate(const SimulateArgs& args) {
  if (args.trials < 1 || args.trials > 100000)
    throw Error(ErrorKind::kUsage, "--trials " + std::to_string(args.trials) + " must be within [1, 100000]");
  control::VelocityForm form = control::VelocityForm::kPaper;
  if (args.velocity_form == "dls")
    form = control::VelocityForm::kDampedLeastSquares;
  else if (args.velocity_form != "paper")
    throw Error(ErrorKind::kUsage, "--velocity-form: '" + args.velocity_form + "' is not paper or dls");
  const std::vector<std::string> inputs{args.plan, args.plant, args.scene};
  if (!args.trajectory.empty()) CheckWritable(args.trajectory, inputs);
  if (!args.metrics.empty()) CheckWritable(args.metrics, inputs);
  if (!args.view.empty()) CheckWritable(args.view, inputs);

  const planner::Plan plan = planner::ParsePlanJson(planner::ReadTextFile(args.plan), args.plan);
  // The scene the flights are judged against: --scene, else the plan's own, else the defaults.
  planner::Scene scene = plan.scene;
  if (!args.scene.empty()) scene = planner::ParseSceneJson(planner::ReadTextFile(args.scene), args.scene);
  model::PlantParams plant;
  if (!args.plant.empty()) plant = model::ParsePlantParamsJson(planner::ReadTextFile(args.plant), args.plant);
  // A contact plan's chains index its own scene's edges: the plant wraps round those.
  if (planner::HasContacts(plan.waypoints) && !args.scene.empty()) {
    const auto own = planner::ContactEdges(plan.scene), given = planner::ContactEdges(scene);
    bool same = own.size() == given.size();
    for (std::size_t i = 0; same && i < own.size(); ++i) same = own[i].a == given[i].a && own[i].b == given[i].b;
    if (!same)
      throw Error(ErrorKind::kUsage, "--scene " + args.scene + ": " + args.plan +
                                         " plans tether contacts on its own scene's obstacle edges, which this "
                                         "scene does not have");
  }
  // Before anything flies: the plan's waypoints within the scene's and the plant's limits (exit 3).
  planner::CheckPlanWithinLimits(plan, scene, plant, args.plan);
  control::FlightOptions options;
  options.executor.controller = plan.controller;
  options.executor.limits = control::RateLimits::FromPlant(plant);
  options.executor.velocity.form = form;
  options.edge_friction = args.edge_friction;
  if (const std::string why = options.Validate(); !why.empty()) throw Error(ErrorKind::kUsage, "--" + why);

  const planner::JudgedFlights flights =
      planner::FlyJudged(plan, scene, plant, options, args.trials, args.seed,
                         !args.trajectory.empty() || !args.view.empty());
  if (!args.trajectory.empty()) WriteFileAtomically(args.trajectory, viewer::TrajectoryCsv(flights.records), inputs);
  if (!args.metrics.empty()) WriteFileAtomically(args.metrics, MetricsJson(args, flights), inputs);
  if (!args.view.empty()) {
    viewer::ViewInput view;
    view.title = std::filesystem::path(args.plan).filename().string();
    view.subtitle = std::string(control::ToString(plan.controller)) + " control, " +
                    std::to_string(plan.waypoints.size()) + " waypoints; " + std::to_string(args.trials) +
                    " simulated trial(s), seed " + std::to_string(args.seed) +
                    (args.plant.empty() ? "" : ", plant " + args.plant);
    view.plan = plan;
    view.scene = scene;
    view.trials = viewer::TrialViewsOf(flights);
    view.measured_source = "tetherplan simulate";
    WriteViewPage(args.view, std::move(view), inputs);
  }
  const std::string summary = Summary(args, plan, scene, flights);
  if (args.trajectory.empty() && args.metrics.empty() && args.view.empty())
    WriteStdout(summary);
  else
    std::cerr << summary;
  return 0;
}

}  // namespace tetherplan::cli
