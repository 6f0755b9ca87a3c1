// What every `tetherplan bench` suite shares: the output directory and the progress bar.
#pragma once

#include <functional>
#include <string>

#include "tetherplan/model/plant_params.hpp"

namespace tetherplan::cli {

// Creates DIR if needed and checks that DIR/results.csv can be written; returns DIR.
// Throws Error(kCannotWrite).
std::string PrepareOutputDirectory(const std::string& dir);

// Writes a suite's DIR/results.{csv,json,md}, the Markdown also on stdout unless `quiet`, and
// says so on stderr (`also`: what else was written, e.g. " and the SVG figures").
void WriteSuiteResults(const std::string& dir, const std::string& csv, const std::string& json,
                       const std::string& markdown, bool quiet, const std::string& also = "");

// A progress bar on stderr, drawn only when stderr is a terminal (the contract).
std::function<void(int, int)> ProgressBar();

// The plant `bench --plant FILE` names (the default plant without it).  Throws Error (65, 66).
struct BenchArgs;
model::PlantParams BenchPlant(const BenchArgs& args);
// "`FILE` (kinematic|dynamic model)", for the suites' reports (`plant` is BenchPlant's).
std::string BenchPlantName(const BenchArgs& args, const model::PlantParams& plant);

// Runs `bench --suite optimizer` (optimizer_bench.cpp).
// `plant`: BenchPlant(args), read once by RunBench.
int RunOptimizerBench(const BenchArgs& args, const model::PlantParams& plant);
// Runs `bench --suite safety` (safety_bench.cpp).
int RunSafetyBench(const BenchArgs& args, const model::PlantParams& plant);

}  // namespace tetherplan::cli
