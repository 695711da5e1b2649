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
  // The usual reasons a write fails, named before the writer (OpenCV, OpenEXR) reports only
  // that it could not open the file.
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw Error(path + ": cannot write (folder " + folder.string() + " does not exist)");
  }
  if (::access(folder.c_str(), W_OK) != 0) {
    throw Error(path + ": cannot write (folder " + folder.string() + ": " + std::strerror(errno) +
                ")");
  }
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

void writeFolderAtomically(const std::string& dir,
                           const std::function<void(const std::string&)>& write,
                           ExistingFolder existing) {
  namespace fs = std::filesystem;
  fs::path target = fs::path(dir).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  if (target.empty()) throw Error("the output folder name is empty");
  const fs::path partial = target.string() + ".partial";
  std::error_code ec;
  if (fs::exists(target, ec) && !fs::is_directory(target, ec)) {
    throw Error(target.string() + ": exists and is not a folder");
  }
  fs::remove_all(partial, ec);
  ec.clear();
  if (!fs::create_directories(partial, ec) || ec) {
    throw Error(partial.string() + ": cannot create the output folder (" +
                (ec ? ec.message() : std::string("it already exists")) + ")");
  }
  try {
    write(partial.string());
    if (!fs::exists(target, ec)) {
      fs::rename(partial, target);
      return;
    }
    if (existing == ExistingFolder::kReplace) {
      // Renames only, so at every moment either the old or the new folder is complete.
      const fs::path old = target.string() + ".old";
      fs::remove_all(old);
      fs::rename(target, old);
      fs::rename(partial, target, ec);
      if (ec) {
        const std::error_code failed = ec;
        fs::rename(old, target, ec);  // put the old folder back under its name
        throw fs::filesystem_error("rename", partial, target, failed);
      }
      fs::remove_all(old, ec);
      return;
    }
    for (const auto& entry : fs::directory_iterator(partial)) {
      fs::rename(entry.path(), target / entry.path().filename());
    }
    fs::remove(partial);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(partial, ec);
    throw Error(target.string() + ": cannot write the results (" + e.code().message() + ")");
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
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
