// `bench --suite paper`: the paper's experiments (Sec. IV, suites.hpp) flown in the simulated
// plant, with the results as CSV, JSON, a Markdown table and SVG figures like the paper's
// (Fig. 8, 9, 11), and with `views` a 3-D page per run.
#include "tetherplan/campaign/paper_suite.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/control/metrics_json.hpp"
#include "tetherplan/model/number_text.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/viewer/svg_figures.hpp"
#include "tetherplan/viewer/view_page.hpp"

namespace tetherplan::campaign {

using model::Fixed;

namespace {

struct Run {
  Experiment experiment;
  planner::Plan plan;
  std::vector<control::FlightRecord> records;
  std::vector<control::TrialMetrics> metrics;
  control::AggregateMetrics aggregate;
};

planner::Plan BuildPlan(const Experiment& e) {
  planner::PlanRequest request;
  request.path = PaperPaths()[e.path].corners;
  request.source = PaperPaths()[e.path].name;
  request.controller = e.controller;
  request.spacing.kind = planner::SpacingSpec::Kind::kUniform;
  request.spacing.interval_m = e.interval_m;
  request.planning = planner::PlanningMode::kOff;  // the paper flew its paths as they are
  request.prediction_trials = 0;
  request.safety.trials = 0;  // no obstacles; the suite flies its own trials
  return planner::MakePlan(request).plan;
}

std::string Name(const Run& r) {
  std::ostringstream os;
  os << PaperPaths()[r.experiment.path].name << "/" << control::ToString(r.experiment.controller) << "/"
     << Fixed(r.experiment.interval_m, 1);
  return os.str();
}

std::string ResultsCsv(const std::vector<Run>& runs) {
  std::string s =
      "path,controller,interval_m,waypoints,in_paper,trial,status,completed,time_s,cross_track_error_mean_m,"
      "cross_track_error_max_m,angular_difference_mean_deg,objective,mode_switches,degraded_steps\n";
  for (const Run& r : runs)
    for (std::size_t t = 0; t < r.metrics.size(); ++t) {
      const auto& m = r.metrics[t];
      s += PaperPaths()[r.experiment.path].name + "," + control::ToString(r.experiment.controller) + "," +
           Fixed(r.experiment.interval_m, 1) + "," + std::to_string(r.plan.waypoints.size()) + "," +
           (r.experiment.in_paper ? "true" : "false") + "," + std::to_string(t) + "," + m.status + "," +
           (m.completed ? "true" : "false") + "," + Fixed(m.time_s, 3) + "," + Fixed(m.cross_track_error_mean_m, 4) +
           "," + Fixed(m.cross_track_error_max_m, 4) + "," + Fixed(m.angular_difference_mean_deg, 3) + "," +
           Fixed(m.objective, 4) + "," + std::to_string(r.records[t].switches.size()) + "," +
           std::to_string(r.records[t].degraded_steps) + "\n";
    }
  return s;
}

std::string ResultsJson(const std::vector<Run>& runs, const SuiteOptions& o) {
  using Json = nlohmann::ordered_json;
  Json doc;
  doc["suite"] = "paper";
  doc["trials_per_configuration"] = o.trials;
  doc["seed"] = o.seed;
  if (!o.plant_file.empty()) doc["plant"] = {{"file", o.plant_file}, {"model", model::ToString(o.plant.model)}};
  doc["configurations"] = Json::array();
  for (const Run& r : runs) {
    Json c;
    c["path"] = PaperPaths()[r.experiment.path].name;
    c["controller"] = control::ToString(r.experiment.controller);
    c["interval_m"] = r.experiment.interval_m;
    c["waypoints"] = r.plan.waypoints.size();
    c["in_paper"] = r.experiment.in_paper;
    c["aggregate"]["completed"] = r.aggregate.completion_rate;
    control::PutMetrics(c["aggregate"], r.aggregate);
    c["trials"] = Json::array();
    for (std::size_t t = 0; t < r.metrics.size(); ++t) {
      const auto& m = r.metrics[t];
      Json trial;
      trial["trial"] = m.trial;
      trial["status"] = m.status;
      trial["completed"] = m.completed;
      control::PutMetrics(trial, m);
      trial["mode_switches"] = r.records[t].switches.size();
      trial["degraded_steps"] = r.records[t].degraded_steps;
      c["trials"].push_back(trial);
    }
    doc["configurations"].push_back(c);
  }
  return doc.dump(2) + "\n";
}

std::string ResultsMarkdown(const std::vector<Run>& runs, const SuiteOptions& o) {
  std::ostringstream s;
  s << "# tetherplan bench --suite paper\n\n"
    << o.trials << " trials per configuration, seed " << o.seed
    << (o.plant_file.empty() ? "" : ", in " + PlantLabel(o)) << "; means over the trials. CTE: cross-track error (m); angle: angular difference (deg, lower is "
       "smoother); done: trials completed.\n";
  for (std::size_t p = 0; p < PaperPaths().size(); ++p) {
    s << "\n## " << PaperPaths()[p].name << ": " << PaperPaths()[p].description << "\n\n"
      << "| interval (m) | waypoints |";
    std::vector<control::ControllerKind> controllers;
    for (const Run& r : runs)
      if (r.experiment.path == static_cast<int>(p) &&
          std::find(controllers.begin(), controllers.end(), r.experiment.controller) == controllers.end())
        controllers.push_back(r.experiment.controller);
    for (auto c : controllers) s << " " << control::ToString(c) << " CTE | angle | done |";
    s << "\n|---|---|";
    for (std::size_t i = 0; i < controllers.size(); ++i) s << "---|---|---|";
    s << "\n";
    for (double h : PaperIntervals()) {
      std::string waypoints;
      std::ostringstream row;
      for (auto c : controllers)
        for (const Run& r : runs)
          if (r.experiment.path == static_cast<int>(p) && r.experiment.controller == c &&
              r.experiment.interval_m == h) {
            waypoints = std::to_string(r.plan.waypoints.size());
            int done = 0;
            for (const auto& m : r.metrics) done += m.completed ? 1 : 0;
            row << " " << Fixed(r.aggregate.cross_track_error_mean_m, 3) << " | "
                << Fixed(r.aggregate.angular_difference_mean_deg, 2) << " | " << done << "/" << r.metrics.size()
                << " |";
          }
      s << "| " << Fixed(h, 1) << " | " << waypoints << " |" << row.str() << "\n";
    }
  }
  // Every trial that did not complete, by name.
  std::ostringstream unfinished;
  for (const Run& r : runs)
    for (const auto& m : r.metrics)
      if (!m.completed)
        unfinished << "- " << Name(r) << " trial " << m.trial << ": " << m.status << " at " << Fixed(m.time_s, 1)
                   << " s\n";
  const std::string u = unfinished.str();
  s << "\n## Trials that did not complete\n\n" << (u.empty() ? "None.\n" : u);
  return s.str();
}

void AddFigures(const std::vector<Run>& runs, std::vector<SuiteFile>& files) {
  for (std::size_t p = 0; p < PaperPaths().size(); ++p) {
    std::map<control::ControllerKind, std::vector<const Run*>> by_controller;
    for (const Run& r : runs)
      if (r.experiment.path == static_cast<int>(p)) by_controller[r.experiment.controller].push_back(&r);
    // The densities flown, and per controller the trials' values at each (the paper's Fig. 8, 9
    // and 11 show the spread over trials, not only the mean).
    std::vector<double> intervals;
    for (const Run& r : runs)
      if (r.experiment.path == static_cast<int>(p) &&
          std::find(intervals.begin(), intervals.end(), r.experiment.interval_m) == intervals.end())
        intervals.push_back(r.experiment.interval_m);
    std::sort(intervals.begin(), intervals.end());
    std::vector<std::string> groups;
    for (double h : intervals) {
      int waypoints = 0;
      for (const Run& r : runs)
        if (r.experiment.path == static_cast<int>(p) && r.experiment.interval_m == h)
          waypoints = static_cast<int>(r.plan.waypoints.size());
      groups.push_back(Fixed(h, h < 1 || h != std::floor(h) ? 1 : 0) + " m (" + std::to_string(waypoints) + " wp)");
    }
    std::vector<viewer::GroupedBoxSeries> accuracy, smoothness;
    for (const auto& [controller, list] : by_controller) {
      std::vector<viewer::TopViewPanel> panels;
      viewer::GroupedBoxSeries a{control::ToString(controller), std::vector<std::vector<double>>(intervals.size())};
      viewer::GroupedBoxSeries sm{control::ToString(controller), std::vector<std::vector<double>>(intervals.size())};
      for (const Run* r : list) {
        viewer::TopViewPanel panel;
        panel.title = Fixed(r->experiment.interval_m, 1) + " m (" + std::to_string(r->plan.waypoints.size()) +
                      " waypoints): " + r->metrics.front().status;
        panel.reference = r->plan.reference;
        for (const auto& w : r->plan.waypoints) panel.waypoints.push_back(w.position);
        // Drawn at 30 Hz: a quarter of the 120 Hz log is finer than the figure can show.
        const model::Polyline truth = control::TruthTrajectory(r->records.front());
        for (std::size_t k = 0; k < truth.size(); k += 4) panel.trajectory.push_back(truth[k]);
        if (!truth.empty()) panel.trajectory.push_back(truth.back());
        panels.push_back(panel);
        const auto g = static_cast<std::size_t>(
            std::find(intervals.begin(), intervals.end(), r->experiment.interval_m) - intervals.begin());
        for (const auto& m : r->metrics) {
          a.values[g].push_back(m.cross_track_error_mean_m);
          sm.values[g].push_back(m.angular_difference_mean_deg);
        }
      }
      const std::string name = PaperPaths()[p].name + "_" + control::ToString(controller);
      files.push_back(SuiteFile{
          "top_view_" + name + ".svg",
          viewer::TopViewSvg("Top view, " + PaperPaths()[p].name + ", " + control::ToString(controller) + " control (trial 0)",
                     panels)});
      accuracy.push_back(a);
      smoothness.push_back(sm);
    }
    const std::string path = PaperPaths()[p].name;
    const std::string trials = std::to_string(runs.front().metrics.size()) + " trials each";
    files.push_back(SuiteFile{"accuracy_" + path + ".svg",
                        viewer::GroupedBoxPlotSvg("Flight accuracy, " + path + " (" + trials + ")",
                                          "waypoint interval (m), and the waypoints it gives",
                                          "cross-track error, mean of a trial (m)", groups, accuracy)});
    files.push_back(SuiteFile{"smoothness_" + path + ".svg",
                        viewer::GroupedBoxPlotSvg("Path smoothness, " + path + " (" + trials + ")",
                                          "waypoint interval (m), and the waypoints it gives",
                                          "angular difference, mean of a trial (deg)", groups, smoothness)});
  }
}

// bench --view: one 3-D page per run, every trial (docs/viewer.md).
void AddViews(const std::vector<Run>& runs, const SuiteOptions& o, std::vector<SuiteFile>& files) {
  const std::string plant_name = PlantLabel(o);
  for (const Run& r : runs) {
    viewer::ViewInput view;
    view.title = Name(r);
    view.subtitle = std::string(control::ToString(r.experiment.controller)) + " control, " +
                    std::to_string(r.plan.waypoints.size()) + " waypoints (uniform " + Fixed(r.experiment.interval_m, 1) +
                    " m); " + std::to_string(r.metrics.size()) + " trials, seed " + std::to_string(o.seed) + ", " +
                    plant_name;
    view.plan = r.plan;
    view.scene = r.plan.scene;
    for (std::size_t t = 0; t < r.records.size(); ++t) view.trials.push_back(viewer::TrialViewOf(r.records[t], r.metrics[t]));
    view.measured_source = "tetherplan bench --suite paper";
    viewer::ComputeMissingFigures(view);
    std::string file = Name(r);  // path1/position/0.2 -> path1_position_0.2.html
    std::replace(file.begin(), file.end(), '/', '_');
    files.push_back(SuiteFile{"views/" + file + ".html", viewer::ViewPageHtml(view)});
  }
}

}  // namespace

SuiteReport RunPaperSuite(const SuiteOptions& o) {
  o.Validate();
  std::vector<Run> runs;
  for (const Experiment& e : PaperExperiments()) {
    Run r;
    r.experiment = e;
    r.plan = BuildPlan(e);
    r.records.resize(static_cast<std::size_t>(o.trials));
    r.metrics.resize(r.records.size());
    runs.push_back(std::move(r));
  }
  // Run r's trial t on DeriveSeed(seed, r * trials + t), the executor told the plant it flies.
  planner::FlightBatch batch;
  for (const Run& r : runs)
    batch.plans.push_back({&r.plan.waypoints, r.experiment.controller, &r.plan.reference,
                           r.plan.smoothness_weight_m_per_deg});
  batch.plants = {o.plant};
  batch.told = o.plant;
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (const planner::BatchFlight& f : planner::TrialsOverBand(static_cast<int>(r), 1, o.trials, o.seed,
                                                                  static_cast<std::uint64_t>(r) * o.trials)) {
      batch.flights.push_back(f);
      // Only trial 0 is drawn (but every trial in a view); the others need no samples once measured.
      batch.flights.back().keep_samples = f.trial == 0 || o.views;
    }
  batch.progress = o.progress;
  std::vector<planner::FlownFlight> flown = planner::FlyBatch(batch);
  for (std::size_t i = 0; i < flown.size(); ++i) {
    Run& r = runs[i / static_cast<std::size_t>(o.trials)];
    const std::size_t t = i % static_cast<std::size_t>(o.trials);
    r.records[t] = std::move(flown[i].record);
    r.metrics[t] = flown[i].metrics;
  }
  for (Run& r : runs) r.aggregate = control::Aggregate(r.metrics);

  SuiteReport report;
  AddFigures(runs, report.files);
  if (o.views) AddViews(runs, o, report.files);
  report.csv = ResultsCsv(runs);
  report.json = ResultsJson(runs, o);
  report.markdown = ResultsMarkdown(runs, o);
  report.also = " and the SVG figures";
  return report;
}

}  // namespace tetherplan::campaign
