#include "tetherplan/model/file_output.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "tetherplan/model/error.hpp"

namespace tetherplan::model {

namespace fs = std::filesystem;

namespace {
[[noreturn]] void CannotWrite(const std::string& path, const std::string& why) {
  throw Error(ErrorKind::kCannotWrite, path + ": cannot write: " + why);
}
}  // namespace

void CheckWritable(const std::string& path, const std::vector<std::string>& inputs) {
  std::error_code ec;
  if (path.empty()) CannotWrite(path, "empty file name");
  if (fs::is_directory(path, ec)) CannotWrite(path, "is a directory");
  for (const auto& input : inputs) {
    if (fs::exists(path, ec) && fs::exists(input, ec) && fs::equivalent(path, input, ec))
      CannotWrite(path, "it is the input file " + input + " (inputs are never overwritten)");
  }
  fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::is_directory(parent, ec)) CannotWrite(path, "directory " + parent.string() + " does not exist");
  if (access(parent.c_str(), W_OK) != 0) CannotWrite(path, std::strerror(errno));
  if (fs::exists(path, ec) && access(path.c_str(), W_OK) != 0) CannotWrite(path, std::strerror(errno));
}

void WriteFileAtomically(const std::string& path, const std::string& content, const std::vector<std::string>& inputs) {
  CheckWritable(path, inputs);
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) CannotWrite(path, std::strerror(errno));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      CannotWrite(path, "write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    CannotWrite(path, std::strerror(err));
  }
}

std::string PrepareOutputDirectory(const std::string& dir, const std::string& probe) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(ErrorKind::kCannotWrite, dir + ": cannot write: not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::kCannotWrite, dir + ": cannot create: " + ec.message());
  CheckWritable(dir + "/" + probe);
  return dir;
}

}  // namespace tetherplan::model
