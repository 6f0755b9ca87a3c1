// `tetherplan calibrate CAMPAIGN.json -o MODEL.json`: the plant-aware prediction model, made by a
// calibration campaign (campaign/calibration.hpp, docs/optimizer.md).  In pieces:
//   tetherplan calibrate CAMPAIGN.json --shard K/N -o SHARD.csv      (each shard's leg outcomes)
//   tetherplan calibrate CAMPAIGN.json --merge SHARD.csv... -o MODEL.json
// or across MPI ranks,
//   mpirun -n R tetherplan-mpi calibrate CAMPAIGN.json -o MODEL.json
// give the same model bytes as one run.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "campaign_command.hpp"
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

// The files the command reads, which its output must not overwrite.
std::vector<std::string> Inputs(const CalibrateArgs& args) {
  std::vector<std::string> inputs{args.campaign};
  inputs.insert(inputs.end(), args.merge.begin(), args.merge.end());
  return inputs;
}

// Reads the campaign and checks the request; throws Error on bad input.
campaign::CalibrationCampaign Setup(const CalibrateArgs& args, const RankExchange* mpi) {
  if (args.output.empty()) throw Error(ErrorKind::kUsage, "calibrate: -o is required (the model, or a shard's outcomes)");
  if (!args.shard.empty() && !args.merge.empty())
    throw Error(ErrorKind::kUsage, "calibrate: --shard and --merge do not go together");
  if (mpi != nullptr && mpi->ranks > 1 && (!args.shard.empty() || !args.merge.empty()))
    throw Error(ErrorKind::kUsage, "tetherplan-mpi calibrate: --shard and --merge are tetherplan's (the ranks are the shards)");
  if (args.flights < 0) throw Error(ErrorKind::kUsage, "--flights " + std::to_string(args.flights) + " must be > 0");
  campaign::CalibrationCampaign c =
      campaign::ParseCalibrationCampaign(planner::ReadTextFile(args.campaign), args.campaign);
  if (args.flights > 0) {
    c.flights = args.flights;
    const std::string why = c.Validate();
    if (!why.empty()) throw Error(ErrorKind::kUsage, "--flights: " + why);
  }
  if (mpi == nullptr || mpi->rank == 0) CheckWritable(args.output, Inputs(args));
  return c;
}

// Every rank flies its slice (rank r of R: the shard r/R); rank 0 gets every outcome, the other
// ranks none.  The fit sorts the outcomes by flight, so the ranks' order does not matter.
std::vector<campaign::LegOutcome> FlyOnRanks(const campaign::CalibrationCampaign& c, RankExchange& mpi) {
  const campaign::Slice slice =
      campaign::SliceOf(std::to_string(mpi.rank) + "/" + std::to_string(mpi.ranks), c.flights);
  const std::string csv = campaign::LegOutcomesCsv(campaign::FlyCalibration(c, [&](std::int64_t f) { return slice.Has(f); }, {}));
  // One header (rank 0's), then every rank's rows.
  const std::string all = mpi.gather(mpi.rank == 0 ? csv : csv.substr(csv.find('\n') + 1));
  // No rank waits for another after the gather: an error in rank 0's fit or write ends the job
  // with its exit code, not with an abort.
  mpi.stopped_together = true;
  if (mpi.rank != 0) return {};
  return campaign::ParseLegOutcomesCsv(all, "the ranks' outcomes");
}

}  // namespace

int RunCalibrate(const CalibrateArgs& args, RankExchange* mpi) {
  campaign::CalibrationCampaign c;
  SetUpTogether(mpi, [&] { c = Setup(args, mpi); });
  const std::vector<std::string> inputs = Inputs(args);

  const auto t0 = std::chrono::steady_clock::now();
  const bool terminal = isatty(fileno(stderr)) != 0;
  auto progress = [&](std::int64_t done, std::int64_t total) {
    if (terminal) std::fprintf(stderr, "\rcalibrate: %lld / %lld flights", static_cast<long long>(done),
                               static_cast<long long>(total));
  };
  std::vector<campaign::LegOutcome> outcomes;
  if (mpi != nullptr && mpi->ranks > 1) {
    outcomes = FlyOnRanks(c, *mpi);
    if (mpi->rank != 0) return 0;
  } else if (!args.merge.empty()) {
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
