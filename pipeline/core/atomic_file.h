// Writing results under a temporary name and renaming them into place.
#pragma once

#include <functional>
#include <string>

namespace rig {

// Calls write(tempPath) to produce the file, then renames tempPath onto `path`. If write throws
// or the rename fails, the temporary file is removed and rig::Error names `path`: a reader
// never sees a half-written result under the final name.
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

// What happens to an existing output folder when the new one is complete.
enum class ExistingFolder {
  kMerge,    // the new files are renamed into it; files of other names there are kept
  kReplace,  // it is swapped for the new folder whole (kept as `dir`.old until the new one is in)
};

// Writes a folder of results the same way: write(partialDir) fills `dir`.partial (a stale one
// from an earlier crash is removed first), then it is moved into place: renamed whole when `dir`
// does not exist yet, else as `existing` says. If write throws, `dir`.partial is removed and
// `dir` is left as it was; a folder that cannot be created is one rig::Error naming it.
void writeFolderAtomically(const std::string& dir,
                           const std::function<void(const std::string& partialDir)>& write,
                           ExistingFolder existing = ExistingFolder::kMerge);

// Throws rig::Error naming `path` unless it is an existing readable regular file.
void requireReadableFile(const std::string& path);

}  // namespace rig
