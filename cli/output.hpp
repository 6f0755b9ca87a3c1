// Output the contract's way: files whole or not at all (model/file_output.hpp), stdout at once,
// numbers formatted without the locale.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tetherplan/model/file_output.hpp"
#include "tetherplan/model/json_document.hpp"
#include "tetherplan/model/number_text.hpp"

namespace tetherplan::cli {

// Whole or not at all, never over an input (model/file_output.hpp).
using model::CheckWritable;
using model::PrepareOutputDirectory;
using model::WriteFileAtomically;

// Writes everything to stdout at once; throws Error(kCannotWrite) if stdout fails.
void WriteStdout(const std::string& content);

using model::NumberOrNull;  // a finite number, or null (model/json_document.hpp)

using model::Fixed;  // fixed-point with `decimals` digits, locale-independent, "-0" printed as "0"

}  // namespace tetherplan::cli
