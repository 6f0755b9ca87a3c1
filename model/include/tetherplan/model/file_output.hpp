// Files written the contract's way, by every library that writes one (plans, campaign directories,
// suite results, exports, pages): whole (a temporary file, then a rename) or not at all, and never
// over an input.
#pragma once

#include <string>
#include <vector>

namespace tetherplan::model {

// Throws Error(kCannotWrite) if `path` is a directory, is one of `inputs`, or cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content,
                         const std::vector<std::string>& inputs = {});

// Checks up front that `path` could be written (not a directory, not an input, parent exists),
// so that a long run does not fail at its end.  Throws Error(kCannotWrite).
void CheckWritable(const std::string& path, const std::vector<std::string>& inputs = {});

// Creates the directory `dir` if needed and checks that `dir`/`probe` could be written; returns
// `dir`.  Throws Error(kCannotWrite) naming it.
std::string PrepareOutputDirectory(const std::string& dir, const std::string& probe = "results.csv");

}  // namespace tetherplan::model
