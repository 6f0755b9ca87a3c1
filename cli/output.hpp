// Output the contract's way: files whole or not at all (model/file_output.hpp), stdout at once,
// numbers formatted without the locale.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tetherplan/model/file_output.hpp"
#include "tetherplan/model/number_text.hpp"

namespace tetherplan::cli {

// Whole or not at all, never over an input (model/file_output.hpp).
using model::CheckWritable;
using model::PrepareOutputDirectory;
using model::WriteFileAtomically;

// Writes everything to stdout at once; throws Error(kCannotWrite) if stdout fails.
void WriteStdout(const std::string& content);

// A finite number, or null: a clearance where there was nothing to clear.
inline nlohmann::ordered_json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

using model::Fixed;  // fixed-point with `decimals` digits, locale-independent, "-0" printed as "0"

}  // namespace tetherplan::cli
