// The options of `tetherplan bench`, shared by tetherplan and tetherplan-mpi (which takes the
// same arguments).
#pragma once

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace tetherplan::cli {

// Adds the options to `bench_cmd`; call FinishBenchArgs after parsing.
inline CLI::Option* AddBenchOptions(CLI::App* bench_cmd, BenchArgs& bench) {
  bench_cmd->add_option("--suite", bench.suite, "paper | optimizer | safety | robustness")->capture_default_str();
  bench_cmd->add_option(
      "--campaign", bench.campaign,
      "campaign JSON (docs/campaigns.md), or a built-in one: paper, optimizer, robustness, robustness-dynamic");
  bench_cmd->add_option("--trials", bench.trials, "trials per configuration (default: paper 3, optimizer 40)");
  bench_cmd->add_option("--flights", bench.flights, "the campaign's (or suite's) size in flights");
  bench_cmd->add_option("--shard", bench.shard, "K/N: fly the K-th of N balanced slices of the campaign (K from 0)");
  bench_cmd->add_flag("--resume", bench.resume, "keep the flights an interrupted campaign finished");
  bench_cmd->add_option("--threads", bench.threads, "threads (0: every core)")->capture_default_str();
  bench_cmd->add_option("--out", bench.out, "output directory")->capture_default_str();
  CLI::Option* seed = bench_cmd->add_option("--seed", bench.seed, "random seed")->capture_default_str();
  bench_cmd->add_flag("--quiet", bench.quiet, "no summary on stdout");
  bench_cmd->add_flag("--view", bench.view, "the paper suite: a 3-D page per run in DIR/views/ (HTML)");
  bench_cmd->add_option("--plant", bench.plant, "plant parameters JSON the suite flies in (kinematic or dynamic)");
  return seed;
}

}  // namespace tetherplan::cli
