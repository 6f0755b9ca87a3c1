// `tetherplan bench --suite paper`: the paper's experiments in the simulated plant, with the
// results as CSV, JSON, a Markdown table and SVG figures like the paper's.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "campaign_command.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/viewer/svg_figures.hpp"
#include "bench_common.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/control/metrics_json.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"
#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/viewer/view_page.hpp"

namespace tetherplan::cli {

namespace {

struct Run {
  campaign::Experiment experiment;
  planner::Plan plan;
  std::vector<control::FlightRecord> records;
  std::vector<control::TrialMetrics> metrics;
  control::AggregateMetrics aggregate;
};

planner::Plan BuildPlan(const campaign::Experiment& e) {
  planner::PlanRequest request;
  request.path = campaign::PaperPaths()[e.path].corners;
  request.source = campaign::PaperPaths()[e.path].name;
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
  os << campaign::PaperPaths()[r.experiment.path].name << "/" << control::ToString(r.experiment.controller) << "/"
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
      s += campaign::PaperPaths()[r.experiment.path].name + "," + control::ToString(r.experiment.controller) + "," +
           Fixed(r.experiment.interval_m, 1) + "," + std::to_string(r.plan.waypoints.size()) + "," +
           (r.experiment.in_paper ? "true" : "false") + "," + std::to_string(t) + "," + m.status + "," +
           (m.completed ? "true" : "false") + "," + Fixed(m.time_s, 3) + "," + Fixed(m.cross_track_error_mean_m, 4) +
           "," + Fixed(m.cross_track_error_max_m, 4) + "," + Fixed(m.angular_difference_mean_deg, 3) + "," +
           Fixed(m.objective, 4) + "," + std::to_string(r.records[t].switches.size()) + "," +
           std::to_string(r.records[t].degraded_steps) + "\n";
    }
  return s;
}

std::string ResultsJson(const std::vector<Run>& runs, const BenchArgs& args, const model::PlantParams& plant) {
  using Json = nlohmann::ordered_json;
  Json doc;
  doc["suite"] = args.suite;
  doc["trials_per_configuration"] = args.trials;
  doc["seed"] = args.seed;
  if (!args.plant.empty()) doc["plant"] = {{"file", args.plant}, {"model", model::ToString(plant.model)}};
  doc["configurations"] = Json::array();
  for (const Run& r : runs) {
    Json c;
    c["path"] = campaign::PaperPaths()[r.experiment.path].name;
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

std::string ResultsMarkdown(const std::vector<Run>& runs, const BenchArgs& args, const model::PlantParams& plant) {
  std::ostringstream s;
  s << "# tetherplan bench --suite " << args.suite << "\n\n"
    << args.trials << " trials per configuration, seed " << args.seed
    << (args.plant.empty() ? "" : ", in " + BenchPlantName(args, plant)) << "; means over the trials. CTE: cross-track error (m); angle: angular difference (deg, lower is "
       "smoother); done: trials completed.\n";
  for (std::size_t p = 0; p < campaign::PaperPaths().size(); ++p) {
    s << "\n## " << campaign::PaperPaths()[p].name << ": " << campaign::PaperPaths()[p].description << "\n\n"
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
    for (double h : campaign::PaperIntervals()) {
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

void WriteFigures(const std::vector<Run>& runs, const std::string& dir) {
  for (std::size_t p = 0; p < campaign::PaperPaths().size(); ++p) {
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
      const std::string name = campaign::PaperPaths()[p].name + "_" + control::ToString(controller);
      WriteFileAtomically(
          dir + "/top_view_" + name + ".svg",
          viewer::TopViewSvg("Top view, " + campaign::PaperPaths()[p].name + ", " + control::ToString(controller) + " control (trial 0)",
                     panels));
      accuracy.push_back(a);
      smoothness.push_back(sm);
    }
    const std::string path = campaign::PaperPaths()[p].name;
    const std::string trials = std::to_string(runs.front().metrics.size()) + " trials each";
    WriteFileAtomically(dir + "/accuracy_" + path + ".svg",
                        viewer::GroupedBoxPlotSvg("Flight accuracy, " + path + " (" + trials + ")",
                                          "waypoint interval (m), and the waypoints it gives",
                                          "cross-track error, mean of a trial (m)", groups, accuracy));
    WriteFileAtomically(dir + "/smoothness_" + path + ".svg",
                        viewer::GroupedBoxPlotSvg("Path smoothness, " + path + " (" + trials + ")",
                                          "waypoint interval (m), and the waypoints it gives",
                                          "angular difference, mean of a trial (deg)", groups, smoothness));
  }
}

// bench --view: one 3-D page per run, every trial (docs/viewer.md).
void WriteViews(const std::vector<Run>& runs, const BenchArgs& args, const std::string& plant_name) {
  const std::string dir = args.out + "/views";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::kCannotWrite, dir + ": cannot create: " + ec.message());
  for (const Run& r : runs) {
    viewer::ViewInput view;
    view.title = Name(r);
    view.subtitle = std::string(control::ToString(r.experiment.controller)) + " control, " +
                    std::to_string(r.plan.waypoints.size()) + " waypoints (uniform " + Fixed(r.experiment.interval_m, 1) +
                    " m); " + std::to_string(r.metrics.size()) + " trials, seed " + std::to_string(args.seed) + ", " +
                    plant_name;
    view.plan = r.plan;
    view.scene = r.plan.scene;
    for (std::size_t t = 0; t < r.records.size(); ++t) view.trials.push_back(viewer::TrialViewOf(r.records[t], r.metrics[t]));
    view.measured_source = "tetherplan bench --suite paper";
    viewer::ComputeMissingFigures(view);
    std::string file = Name(r);  // path1/position/0.2 -> path1_position_0.2.html
    std::replace(file.begin(), file.end(), '/', '_');
    WriteFileAtomically(dir + "/" + file + ".html", viewer::ViewPageHtml(view));
  }
}

}  // namespace

std::string PrepareOutputDirectory(const std::string& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw Error(ErrorKind::kCannotWrite, dir + ": cannot write: not a directory");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::kCannotWrite, dir + ": cannot create: " + ec.message());
  CheckWritable(dir + "/results.csv");
  return dir;
}

void WriteSuiteResults(const std::string& dir, const std::string& csv, const std::string& json,
                       const std::string& markdown, bool quiet, const std::string& also) {
  WriteFileAtomically(dir + "/results.csv", csv);
  WriteFileAtomically(dir + "/results.json", json);
  WriteFileAtomically(dir + "/results.md", markdown);
  if (!quiet) WriteStdout(markdown);
  std::cerr << "tetherplan: wrote " << dir << "/results.{csv,json,md}" << also << "\n";
}

model::PlantParams BenchPlant(const BenchArgs& args) {
  if (args.plant.empty()) return model::PlantParams{};
  return model::ParsePlantParamsJson(planner::ReadTextFile(args.plant), args.plant);
}

std::string BenchPlantName(const BenchArgs& args, const model::PlantParams& plant) {
  if (args.plant.empty()) return "the default plant";
  return "`" + args.plant + "` (" + model::ToString(plant.model) + " model)";
}

std::function<void(int, int)> ProgressBar() {
  if (isatty(STDERR_FILENO) == 0) return {};
  return [](int done, int total) {
    const int width = 40, filled = done * width / total;
    std::fprintf(stderr, "\r[%.*s%*s] %d/%d trials", filled, "########################################", width - filled,
                 "", done, total);
    if (done == total) std::fprintf(stderr, "\n");
  };
}

int RunBench(const BenchArgs& given) {
  BenchArgs args = given;
  if (args.flights < 0) throw Error(ErrorKind::kUsage, "--flights " + std::to_string(args.flights) + " must be >= 0");
  if (args.threads > 4096) throw Error(ErrorKind::kUsage, "--threads " + std::to_string(args.threads) + " must be <= 4096");
  // Campaigns: a campaign file, a built-in one, or the robustness suite (itself a campaign).
  if (!args.campaign.empty() || args.suite == "robustness") {
    if (args.view)
      throw Error(ErrorKind::kUsage, "--view: the paper suite writes a page per run; for a campaign's flight, "
                                     "replay it with --trajectory and run tetherplan view");
    if (args.trials != 0) throw Error(ErrorKind::kUsage, "--trials: a campaign's size is --flights (or its \"trials\")");
    return RunCampaignBench(args);
  }
  if (args.suite != "paper" && args.suite != "optimizer" && args.suite != "safety")
    throw Error(ErrorKind::kUsage, "--suite: '" + args.suite + "' is not a suite (paper, optimizer, safety, robustness)");
  if (args.view && args.suite != "paper")
    throw Error(ErrorKind::kUsage, "--view: the paper suite writes a page per run; for a campaign's flight, "
                                   "replay it with --trajectory and run tetherplan view");
  if (!args.shard.empty() || args.resume)
    throw Error(ErrorKind::kUsage, "--shard and --resume are for campaigns (--campaign, --suite robustness)");
  if (args.threads > 0) control::SetDefaultThreads(args.threads);
  // --flights N: the suite's trials per configuration so that it flies at least N flights.
  if (args.flights > 0) {
    if (args.trials != 0) throw Error(ErrorKind::kUsage, "--flights and --trials: give one");
    const std::int64_t per_trial = args.suite == "paper"       ? static_cast<std::int64_t>(campaign::PaperExperiments().size())
                                   : args.suite == "optimizer" ? 8 * 4 * 16 * 2
                                                               : 16 * 12;
    args.trials = static_cast<int>(std::min<std::int64_t>((args.flights + per_trial - 1) / per_trial, 100000));
  }
  // 0: the suite's own default (the paper ran 3 trials; the optimiser's comparison needs more).
  if (args.trials == 0) args.trials = args.suite == "paper" ? 3 : args.suite == "safety" ? 250 : 40;
  const int max_trials = args.flights > 0 ? 100000 : 1000;
  if (args.trials < 1 || args.trials > max_trials)
    throw Error(ErrorKind::kUsage, "--trials " + std::to_string(args.trials) + " must be within [1, " +
                                       std::to_string(max_trials) + "]");
  const model::PlantParams plant = BenchPlant(args);  // a bad file fails before anything is written
  if (args.suite == "optimizer") return RunOptimizerBench(args, plant);
  if (args.suite == "safety") return RunSafetyBench(args, plant);
  PrepareOutputDirectory(args.out);

  std::vector<Run> runs;
  for (const campaign::Experiment& e : campaign::PaperExperiments()) {
    Run r;
    r.experiment = e;
    r.plan = BuildPlan(e);
    r.records.resize(static_cast<std::size_t>(args.trials));
    r.metrics.resize(r.records.size());
    runs.push_back(std::move(r));
  }
  // Run r's trial t on DeriveSeed(seed, r * trials + t), the executor told the plant it flies.
  planner::FlightBatch batch;
  for (const Run& r : runs)
    batch.plans.push_back({&r.plan.waypoints, r.experiment.controller, &r.plan.reference,
                           r.plan.smoothness_weight_m_per_deg});
  batch.plants = {plant};
  batch.told = plant;
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (const planner::BatchFlight& f : planner::TrialsOverBand(static_cast<int>(r), 1, args.trials, args.seed,
                                                                  static_cast<std::uint64_t>(r) * args.trials)) {
      batch.flights.push_back(f);
      // Only trial 0 is drawn (but every trial in a view); the others need no samples once measured.
      batch.flights.back().keep_samples = f.trial == 0 || args.view;
    }
  batch.progress = ProgressBar();
  std::vector<planner::FlownFlight> flown = planner::FlyBatch(batch);
  for (std::size_t i = 0; i < flown.size(); ++i) {
    Run& r = runs[i / static_cast<std::size_t>(args.trials)];
    const std::size_t t = i % static_cast<std::size_t>(args.trials);
    r.records[t] = std::move(flown[i].record);
    r.metrics[t] = flown[i].metrics;
  }
  for (Run& r : runs) r.aggregate = control::Aggregate(r.metrics);

  WriteFigures(runs, args.out);
  if (args.view) WriteViews(runs, args, BenchPlantName(args, plant));
  WriteSuiteResults(args.out, ResultsCsv(runs), ResultsJson(runs, args, plant), ResultsMarkdown(runs, args, plant), args.quiet,
                    " and the SVG figures");
  return 0;
}

}  // namespace tetherplan::cli
