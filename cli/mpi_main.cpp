// tetherplan-mpi: `tetherplan bench` and `tetherplan calibrate` across MPI ranks.  They take the
// same arguments; a campaign (--campaign, --suite robustness, a calibration campaign) is split into
// one balanced slice per rank, each rank flies its own, and rank 0 gathers the rows and writes the
// same bytes as the single-process run.  The other suites run on rank 0 alone.  Usage:
//   mpirun -n R tetherplan-mpi bench --campaign FILE --out DIR
//   mpirun -n R tetherplan-mpi calibrate CAMPAIGN.json -o MODEL.json
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "bench_options.hpp"
#include "calibrate_options.hpp"
#include "campaign_command.hpp"
#include "commands.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/model/error.hpp"

namespace {

// Every rank's rows to rank 0, in rank order (the ranks' slices are in flight order).
std::string Gather(const std::string& rows) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  // Sizes as doubles would lose nothing below 2^53; MPI counts are int, so a rank's rows must
  // stay under 2 GiB (about 10^7 flights).
  if (rows.size() > static_cast<std::size_t>(2147483647))
    throw tetherplan::Error(tetherplan::ErrorKind::kUsage, "a rank's rows exceed 2 GiB: use more ranks or shards");
  const int size = static_cast<int>(rows.size());
  std::vector<int> sizes(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks));
  MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (rank == 0) {
    long long total = 0;
    for (int r = 0; r < ranks; ++r) {
      offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
      total += sizes[static_cast<std::size_t>(r)];
    }
    if (total > 2147483647LL)
      throw tetherplan::Error(tetherplan::ErrorKind::kUsage, "the gathered rows exceed 2 GiB: use shards and merge");
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(rows.data(), size, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  return all;
}

int Fail(const std::string& message, int code) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  CLI::App app{"tetherplan-mpi: tetherplan bench and calibrate across MPI ranks (the same arguments and bytes)"};
  app.require_subcommand(1);
  tetherplan::cli::BenchArgs bench;
  CLI::App* bench_cmd = app.add_subcommand("bench", "run a campaign across the ranks (other suites on rank 0)");
  CLI::Option* seed = tetherplan::cli::AddBenchOptions(bench_cmd, bench);
  tetherplan::cli::CalibrateArgs calibrate;
  CLI::App* calibrate_cmd = tetherplan::cli::AddCalibrateCommand(app, calibrate);
  tetherplan::cli::RankExchange exchange;
  exchange.rank = rank;
  exchange.ranks = ranks;
  exchange.gather = Gather;
  exchange.all_ok = [](bool ok) {
    int mine = ok ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return all == 1;
  };
  int code = 0;
  try {
    app.parse(argc, argv);
    bench.seed_given = seed->count() > 0;
    const bool campaign = !bench.campaign.empty() || bench.suite == "robustness";
    if (app.got_subcommand(calibrate_cmd)) {
      // One thread per rank unless the machine has more cores than ranks.
      if (ranks > 1) tetherplan::control::SetDefaultThreads(std::max(1u, std::thread::hardware_concurrency() / static_cast<unsigned>(ranks)));
      code = tetherplan::cli::RunCalibrate(calibrate, &exchange);
    } else if (campaign) {
      if (bench.trials != 0)
        throw tetherplan::Error(tetherplan::ErrorKind::kUsage, "--trials: a campaign's size is --flights");
      if (bench.threads == 0) bench.threads = 1;  // one thread per rank unless told otherwise
      code = tetherplan::cli::RunCampaignBench(bench, &exchange);
    } else if (rank == 0) {
      code = tetherplan::cli::RunBench(bench);
    }
  } catch (const CLI::CallForHelp& e) {
    code = rank == 0 ? app.exit(e, std::cout, std::cerr) : 0;
  } catch (const CLI::ParseError& e) {
    code = rank == 0 ? Fail(std::string(e.what()) + " (run 'tetherplan-mpi --help')", 64) : 64;
  } catch (const tetherplan::Error& e) {
    code = tetherplan::ExitCode(e.kind());
    if (rank == 0 && *e.what() != '\0') Fail(e.what(), code);
    // A rank that failed while the others fly would leave them waiting at the gather.
    if (ranks > 1 && !exchange.stopped_together && (rank != 0 || *e.what() != '\0')) {
      if (rank != 0) Fail(e.what(), code);
      MPI_Abort(MPI_COMM_WORLD, code);
    }
  } catch (const std::exception& e) {
    code = 70;
    Fail(std::string("internal: ") + e.what(), code);
    if (ranks > 1) MPI_Abort(MPI_COMM_WORLD, code);
  }
  // A rank that failed before the gather would leave the others waiting: abort the job then.
  int worst = code;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
