// `tetherplan bench`: the built-in suites (campaign/paper_suite.hpp, optimizer_suite.hpp,
// safety_suite.hpp) and campaigns (campaign_command.hpp): the arguments checked, the results
// written.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "bench_common.hpp"
#include "campaign_command.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "tetherplan/campaign/optimizer_suite.hpp"
#include "tetherplan/campaign/paper_suite.hpp"
#include "tetherplan/campaign/safety_suite.hpp"
#include "tetherplan/campaign/suites.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"

namespace tetherplan::cli {

void WriteSuiteReport(const std::string& dir, const campaign::SuiteReport& report, bool quiet) {
  for (const campaign::SuiteFile& f : report.files) {
    const std::filesystem::path sub = std::filesystem::path(f.name).parent_path();
    if (!sub.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(dir + "/" + sub.string(), ec);
      if (ec) throw Error(ErrorKind::kCannotWrite, dir + "/" + sub.string() + ": cannot create: " + ec.message());
    }
    WriteFileAtomically(dir + "/" + f.name, f.text);
  }
  WriteFileAtomically(dir + "/results.csv", report.csv);
  WriteFileAtomically(dir + "/results.json", report.json);
  WriteFileAtomically(dir + "/results.md", report.markdown);
  if (!quiet) WriteStdout(report.markdown);
  std::cerr << "tetherplan: wrote " << dir << "/results.{csv,json,md}" << report.also << "\n";
}

model::PlantParams BenchPlant(const BenchArgs& args) {
  if (args.plant.empty()) return model::PlantParams{};
  return model::ParsePlantParamsJson(planner::ReadTextFile(args.plant), args.plant);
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
  campaign::SuiteOptions o;
  o.trials = args.trials;
  o.seed = args.seed;
  o.plant = BenchPlant(args);  // a bad file fails before anything is written
  o.plant_file = args.plant;
  o.views = args.view;
  o.progress = ProgressBar();
  o.log = [](const std::string& m) { std::cerr << "tetherplan: " << m << "\n"; };
  PrepareOutputDirectory(args.out);
  const campaign::SuiteReport report = args.suite == "optimizer" ? campaign::RunOptimizerSuite(o)
                                       : args.suite == "safety"  ? campaign::RunSafetySuite(o)
                                                                 : campaign::RunPaperSuite(o);
  WriteSuiteReport(args.out, report, args.quiet);
  return 0;
}

}  // namespace tetherplan::cli
