// The subcommands of `tetherplan`, each taking its parsed options and returning an exit code.
// Errors are thrown as tetherplan::Error and turned into `error:` lines by main().
#pragma once

#include <cstdint>
#include <string>

namespace tetherplan::cli {

struct PlanArgs {
  std::string input;
  std::string output;  // empty: stdout
  std::string scene;
  std::string controller = "composite";
  std::string spacing = "optimized";
  std::string planning = "auto";
  double smoothness_weight = 0.01;
  std::uint64_t seed = 0;
  std::string planner = "rrtconnect";
  double planning_time_s = 1.0;
};
int RunPlan(const PlanArgs& args);

struct SimulateArgs {
  std::string plan;
  int trials = 1;
  std::uint64_t seed = 0;
  std::string trajectory;
  std::string metrics;
  std::string plant;
  std::string velocity_form = "paper";  // paper | dls
};
int RunSimulate(const SimulateArgs& args);

struct BenchArgs {
  std::string suite = "paper";
  int trials = 3;
  std::string out = "bench-out";
  std::uint64_t seed = 1;
  bool quiet = false;  // no summary on stdout
};
int RunBench(const BenchArgs& args);

}  // namespace tetherplan::cli
