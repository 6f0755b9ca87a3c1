// `tetherplan bench --campaign FILE` (and `--suite robustness`), `tetherplan merge`, `tetherplan
// replay`: Monte Carlo campaigns in deterministic shards, resumable, merged to the bytes of one
// run (docs/campaigns.md).  tetherplan-mpi runs the same through a RankExchange.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "commands.hpp"

namespace tetherplan::cli {

// How an MPI job splits a campaign: this process is rank `rank` of `ranks`; `gather` collects
// every rank's rows (text, one per line) at rank 0 and returns them there (empty elsewhere).
struct RankExchange {
  int rank = 0, ranks = 1;
  std::function<std::string(const std::string& rows)> gather;
  // True on every rank iff `ok` is true on every rank (a collective: a rank that cannot start,
  // say rank 0 unable to write DIR, stops all of them before any waits for the others).
  std::function<bool(bool ok)> all_ok;
  // Set when the run stopped at that collective: every rank then returns the same error and
  // rank 0 reports it.
  bool stopped_together = false;
};

// Runs `setup` (reading and checking the input) on every rank; when it fails on any rank, every
// rank stops at this collective (stopped_together) with an error, rank 0 reporting why.  Without
// `mpi`, it just runs `setup`.
void SetUpTogether(RankExchange* mpi, const std::function<void()>& setup);

// Runs bench --campaign / --suite robustness.  With `mpi`, every rank flies its slice and rank 0
// writes the outputs.
int RunCampaignBench(const BenchArgs& args, RankExchange* mpi = nullptr);

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
};
int RunMerge(const MergeArgs& args);

struct ReplayArgs {
  std::string flights;  // DIR/flights.csv
  std::int64_t flight = -1;
  std::string trajectory;
  std::string plan;  // the plan the flight flew (JSON)
  std::string view;  // the flight's 3-D page (docs/viewer.md)
};
int RunReplay(const ReplayArgs& args);

}  // namespace tetherplan::cli
