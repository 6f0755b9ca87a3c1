// Output the contract's way: a file is written whole (temporary file, then rename) or not at
// all, never over an input; numbers are formatted without the locale.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tetherplan/model/number_text.hpp"

namespace tetherplan::cli {

// Throws Error(kCannotWrite) if `path` is a directory, is one of `inputs`, or cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content,
                         const std::vector<std::string>& inputs = {});

// Checks up front that `path` could be written (not a directory, not an input, parent exists),
// so that a long run does not fail at its end.  Throws Error(kCannotWrite).
void CheckWritable(const std::string& path, const std::vector<std::string>& inputs = {});

// Writes everything to stdout at once; throws Error(kCannotWrite) if stdout fails.
void WriteStdout(const std::string& content);

// A finite number, or null: a clearance where there was nothing to clear.
inline nlohmann::ordered_json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

using model::Fixed;  // fixed-point with `decimals` digits, locale-independent, "-0" printed as "0"

}  // namespace tetherplan::cli
