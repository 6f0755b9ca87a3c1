// The one exception type of tetherplan's API boundary (parsing, configuration, planning).
// Control steps never throw: they return a status (see control/step_status.hpp).
#pragma once

#include <stdexcept>
#include <string>

namespace tetherplan {

// What went wrong, in the terms of the contract's exit codes.
enum class ErrorKind {
  kUsage,           // 64: bad option value, unknown flag
  kMalformedInput,  // 65: syntax, non-finite number, too few points, bad config
  kCannotOpen,      // 66: input file cannot be opened
  kInfeasible,      // 3: a limit that no plan can satisfy
  kNoPlan,          // 4: no safe plan within the time limit
  kCannotWrite,     // 73: output cannot be created
  kInternal,        // 70: a bug
};

// The process exit code the contract assigns to an error kind.
int ExitCode(ErrorKind kind);
const char* ToString(ErrorKind kind);

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace tetherplan
