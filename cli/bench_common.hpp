// What every `tetherplan bench` suite shares on the command line: the plant file, the progress
// bar and the results written.
#pragma once

#include <functional>
#include <string>

#include "tetherplan/campaign/suite_report.hpp"
#include "tetherplan/model/plant_params.hpp"

namespace tetherplan::cli {

// Writes a suite's files, then DIR/results.{csv,json,md}, the Markdown also on stdout unless
// `quiet`, and says so on stderr.
void WriteSuiteReport(const std::string& dir, const campaign::SuiteReport& report, bool quiet);

// A progress bar on stderr, drawn only when stderr is a terminal (the contract).
std::function<void(int, int)> ProgressBar();

// The plant `bench --plant FILE` names (the default plant without it).  Throws Error (65, 66).
struct BenchArgs;
model::PlantParams BenchPlant(const BenchArgs& args);

}  // namespace tetherplan::cli
