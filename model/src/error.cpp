#include "tetherplan/model/error.hpp"

namespace tetherplan {

int ExitCode(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kUsage:
      return 64;
    case ErrorKind::kMalformedInput:
      return 65;
    case ErrorKind::kCannotOpen:
      return 66;
    case ErrorKind::kInfeasible:
      return 3;
    case ErrorKind::kNoPlan:
      return 4;
    case ErrorKind::kCannotWrite:
      return 73;
    case ErrorKind::kInternal:
      return 70;
  }
  return 70;
}

const char* ToString(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kUsage:
      return "usage";
    case ErrorKind::kMalformedInput:
      return "malformed_input";
    case ErrorKind::kCannotOpen:
      return "cannot_open";
    case ErrorKind::kInfeasible:
      return "infeasible";
    case ErrorKind::kNoPlan:
      return "no_plan";
    case ErrorKind::kCannotWrite:
      return "cannot_write";
    case ErrorKind::kInternal:
      return "internal";
  }
  return "internal";
}

}  // namespace tetherplan
