// Writing results under a temporary name and renaming them into place.
#pragma once

#include <functional>
#include <string>

namespace rig {

// Calls write(tempPath) to produce the file, then renames tempPath onto `path`. If write throws
// or the rename fails, the temporary file is removed and rig::Error names `path`: a reader
// never sees a half-written result under the final name.
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

// Writes a folder of results the same way: write(partialDir) fills `dir`.partial (a stale one
// from an earlier crash is removed first), then its files move into `dir`: the whole folder is
// renamed into place when `dir` does not exist yet, or each file is renamed into an existing
// `dir` (files of other names there are kept). If write throws, `dir`.partial is removed and
// `dir` is left as it was; a folder that cannot be created is one rig::Error naming it.
void writeFolderAtomically(const std::string& dir,
                           const std::function<void(const std::string& partialDir)>& write);

// Throws rig::Error naming `path` unless it is an existing readable regular file.
void requireReadableFile(const std::string& path);

}  // namespace rig
