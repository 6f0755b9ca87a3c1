// The subcommands of `tetherplan`, each taking its parsed options and returning an exit code.
// Errors are thrown as tetherplan::Error and turned into `error:` lines by main().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tetherplan/planner/detour.hpp"

namespace tetherplan::cli {

struct PlanArgs {
  std::string input;
  std::string output;  // empty: stdout
  std::string scene;
  std::string controller = "composite";
  std::string spacing = "optimized";
  std::string planning = "auto";
  std::string tether_contact = "forbid";  // forbid|allow (issue 22)
  double edge_friction = 0.0;             // the tether's friction at an edge (dynamic plant)
  double smoothness_weight = 0.01;
  std::uint64_t seed = 0;
  std::string planner = "rrtconnect";
  // Each detour's budget: RRTConnect's iterations, what makes the plan the same on any machine;
  // the clock is a guard that should not bind (planner::DetourOptions).
  long long planning_iterations = planner::DetourOptions::kDefaultIterations;
  double planning_time_s = planner::DetourOptions().time_limit_s;
  std::string plant;   // the plant to optimise for (default: the model's)
  std::string model;   // the plant-aware prediction model (default: the shipped one)
  std::string pareto;  // CSV of the Pareto front over the smoothness weight (an SVG beside it)
  double max_speed = 0.0;          // used when max_speed_given; else what the plant can follow
  bool max_speed_given = false;
  double plant_band = 0.3;         // fraction of the band of plants around --plant
  int verification_trials = 12;    // per candidate plan
  int safety_trials = 200;         // flights of the finished plan (planner::SafetyOptions)
  bool verbose = false;            // the optimiser's report and wall times on stderr
};
int RunPlan(const PlanArgs& args);

struct SimulateArgs {
  std::string plan;
  int trials = 1;
  std::uint64_t seed = 0;
  std::string trajectory;
  std::string metrics;
  std::string plant;
  std::string scene;  // judge the flights against this scene instead of the plan's own
  std::string velocity_form = "paper";  // paper | dls
  double edge_friction = 0.0;           // the tether's friction at an edge (dynamic plant)
  std::string view;  // the 3-D page of the plan and these flights (docs/viewer.md)
};
int RunSimulate(const SimulateArgs& args);

struct TuneArgs {
  std::string controller = "composite";
  int evaluations = 150;        // NLopt's budget of objective evaluations
  int trials = 8;               // training trials per path and evaluation
  int evaluation_trials = 40;   // per path, on the held-apart seeds
  std::uint64_t seed = 0;
  std::string plant;
  std::string output;  // empty: stdout
  bool gains_only = false;
};
int RunTune(const TuneArgs& args);

struct BenchArgs {
  std::string suite = "paper";
  int trials = 0;  // 0: the suite's default (paper 3, optimizer 40)
  std::string out = "bench-out";
  std::uint64_t seed = 1;
  bool quiet = false;  // no summary on stdout
  bool view = false;   // the paper suite: one 3-D page per run (DIR/views/, docs/viewer.md)
  // Campaigns (docs/campaigns.md): a campaign file, or a built-in one's name (paper, optimizer, robustness,
  // robustness-dynamic).
  std::string campaign;
  std::int64_t flights = 0;  // the campaign's size (0: its own trials); for the suites, their trials
  std::string shard;         // "K/N": the K-th of N balanced slices (0-based)
  bool resume = false;       // keep the flights an interrupted run finished
  unsigned threads = 0;      // 0: every core
  bool seed_given = false;   // --seed given: it overrides the campaign's own
  // The plant the suite flies in (empty: the model's default).  The paper suite flies in it; the
  // optimizer and safety suites derive their judging plants from it, while their plans are still
  // made for the default plant, so that a file of the other model measures their predictions.
  std::string plant;
};
int RunBench(const BenchArgs& args);

struct ViewArgs {
  std::string plan;
  std::string trajectory;  // the flights (simulate --trajectory)
  std::string scene;       // instead of the plan's own
  std::string metrics;     // their statuses and figures (simulate --metrics)
  std::string output;      // the page
};
int RunView(const ViewArgs& args);

struct ExportArgs {
  std::string plan;
  std::string format;  // qgc | mavlink-csv | geojson | csv
  std::string output;  // empty: stdout
  double reel_lat = 0.0, reel_lon = 0.0, reel_alt = 0.0, reel_heading = 0.0;
};
int RunExport(const ExportArgs& args);

struct CalibrateArgs {
  std::string campaign;
  std::string output;                // the model (or, with --shard, the shard's outcomes CSV)
  std::string shard;                 // K/N: fly this slice and write its outcomes
  std::vector<std::string> merge;    // outcome files of every shard: fit the model on them
  long flights = 0;                  // > 0: this many flights instead of the campaign's
};
struct RankExchange;  // campaign_command.hpp
// With `mpi` (tetherplan-mpi calibrate), every rank flies its slice of the campaign and rank 0
// fits and writes the model: the bytes of the single-process run.
int RunCalibrate(const CalibrateArgs& args, RankExchange* mpi = nullptr);

}  // namespace tetherplan::cli
