// `tetherplan calibrate CAMPAIGN.json -o MODEL.json`: the plant-aware prediction model, made by a
// calibration campaign (campaign/calibration.hpp, docs/optimizer.md).  In pieces:
//   tetherplan calibrate CAMPAIGN.json --shard K/N -o SHARD.csv      (each shard's leg outcomes)
//   tetherplan calibrate CAMPAIGN.json --merge SHARD.csv... -o MODEL.json
// gives the same model bytes as one run.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "commands.hpp"
#include "output.hpp"
#include "tetherplan/campaign/calibration.hpp"
#include "tetherplan/campaign/shards.hpp"
#include "tetherplan/model/error.hpp"
#include "tetherplan/planner/path_io.hpp"

namespace tetherplan::cli {

namespace {

// The command as the model file records it: what regenerates it (with -o anywhere; shards and
// their merge record the one run they make up).
std::string CommandLine(const CalibrateArgs& args) {
  std::string s = "tetherplan calibrate " + args.campaign;
  if (args.flights > 0) s += " --flights " + std::to_string(args.flights);
  return s;
}

}  // namespace

int RunCalibrate(const CalibrateArgs& args) {
  if (args.output.empty()) throw Error(ErrorKind::kUsage, "calibrate: -o is required (the model, or a shard's outcomes)");
  if (!args.shard.empty() && !args.merge.empty())
    throw Error(ErrorKind::kUsage, "calibrate: --shard and --merge do not go together");
  if (args.flights < 0) throw Error(ErrorKind::kUsage, "--flights " + std::to_string(args.flights) + " must be > 0");
  campaign::CalibrationCampaign c =
      campaign::ParseCalibrationCampaign(planner::ReadTextFile(args.campaign), args.campaign);
  if (args.flights > 0) {
    c.flights = args.flights;
    const std::string why = c.Validate();
    if (!why.empty()) throw Error(ErrorKind::kUsage, "--flights: " + why);
  }
  std::vector<std::string> inputs{args.campaign};
  inputs.insert(inputs.end(), args.merge.begin(), args.merge.end());
  CheckWritable(args.output, inputs);

  const auto t0 = std::chrono::steady_clock::now();
  const bool terminal = isatty(fileno(stderr)) != 0;
  auto progress = [&](std::int64_t done, std::int64_t total) {
    if (terminal) std::fprintf(stderr, "\rcalibrate: %lld / %lld flights", static_cast<long long>(done),
                               static_cast<long long>(total));
  };
  std::vector<campaign::LegOutcome> outcomes;
  if (!args.merge.empty()) {
    for (const std::string& file : args.merge) {
      std::vector<campaign::LegOutcome> part = campaign::ParseLegOutcomesCsv(planner::ReadTextFile(file, 1u << 30), file);
      outcomes.insert(outcomes.end(), part.begin(), part.end());
    }
  } else {
    const campaign::Slice slice = campaign::SliceOf(args.shard, c.flights);
    outcomes = campaign::FlyCalibration(c, [&](std::int64_t f) { return slice.Has(f); }, progress);
    if (terminal) std::fprintf(stderr, "\n");
    if (!args.shard.empty()) {
      WriteFileAtomically(args.output, campaign::LegOutcomesCsv(outcomes), inputs);
      std::cerr << "calibrate: shard " << args.shard << ": " << outcomes.size() << " leg outcomes in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
      return 0;
    }
  }
  const double fly_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const campaign::CalibrationFit fit = campaign::FitCalibration(c, std::move(outcomes), CommandLine(args));
  WriteFileAtomically(args.output, planner::PlantAwareModelToJson(fit.model), inputs);
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream os;
  os.precision(4);
  auto line = [&](const char* name, const planner::TrainingSummary& s) {
    os << "calibrate: " << name << " network: " << s.train_rows << " rows, " << s.held_out_rows
       << " held out; best epoch " << s.best_epoch << " of " << s.epochs_run << "; held-out RMS";
    const char* units[] = {" m", " deg", ""};
    for (std::size_t o = 0; o < s.held_out_rms.size(); ++o) os << " " << s.held_out_rms[o] << units[o];
    os << " (training";
    for (std::size_t o = 0; o < s.train_rms.size(); ++o) os << " " << s.train_rms[o] << units[o];
    os << ")\n";
  };
  os << "calibrate: " << fit.model.flights << " flights, " << fit.model.observations << " leg observations; flown in "
     << fly_s << " s, fitted in " << total_s - fly_s << " s\n";
  line("velocity", fit.velocity);
  line("position", fit.position);
  std::cerr << os.str();
  return 0;
}

}  // namespace tetherplan::cli
