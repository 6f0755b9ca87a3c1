#include "output.hpp"

#include <cstdio>

#include "tetherplan/model/error.hpp"

namespace tetherplan::cli {

void WriteStdout(const std::string& content) {
  if (std::fwrite(content.data(), 1, content.size(), stdout) != content.size() || std::fflush(stdout) != 0)
    throw Error(ErrorKind::kCannotWrite, "stdout: cannot write");
}

}  // namespace tetherplan::cli
