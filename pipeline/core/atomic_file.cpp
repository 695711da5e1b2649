// Writing results under a temporary name and renaming them into place.
#include "pipeline/core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "pipeline/core/error.h"

namespace rig {

void writeAtomically(const std::string& path,
                     const std::function<void(const std::string&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  // Keep the extension last: several writers (OpenCV, OpenEXR) choose the format by it.
  const std::string tempPath =
      (target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(::getpid()) +
                               target.extension().string()))
          .string();
  try {
    write(tempPath);
  } catch (...) {
    std::remove(tempPath.c_str());
    throw;
  }
  if (std::rename(tempPath.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tempPath.c_str());
    throw Error(path + ": cannot write (" + std::strerror(err) + ")");
  }
}

void requireReadableFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": not a regular file");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw Error(path + ": cannot open for reading");
}

}  // namespace rig
