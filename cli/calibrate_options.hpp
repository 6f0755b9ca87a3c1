// The options of `tetherplan calibrate`, shared by tetherplan and tetherplan-mpi (which takes the
// same arguments).
#pragma once

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace tetherplan::cli {

inline CLI::App* AddCalibrateCommand(CLI::App& app, CalibrateArgs& calibrate) {
  CLI::App* calibrate_cmd = app.add_subcommand(
      "calibrate", "make the plant-aware prediction model from a calibration campaign (docs/optimizer.md)");
  calibrate_cmd->add_option("CAMPAIGN", calibrate.campaign, "calibration campaign JSON")->required();
  calibrate_cmd->add_option("-o,--output", calibrate.output, "the model JSON (with --shard: the shard's outcomes CSV)")
      ->required();
  calibrate_cmd->add_option("--shard", calibrate.shard, "K/N: fly this slice and write its leg outcomes");
  calibrate_cmd->add_option("--merge", calibrate.merge, "the shards' outcome files: fit the model on them");
  calibrate_cmd->add_option("--flights", calibrate.flights, "fly this many flights instead of the campaign's");
  return calibrate_cmd;
}

}  // namespace tetherplan::cli
