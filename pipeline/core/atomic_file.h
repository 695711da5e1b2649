// Writing results under a temporary name and renaming them into place.
#pragma once

#include <functional>
#include <string>

namespace rig {

// Calls write(tempPath) to produce the file, then renames tempPath onto `path`. If write throws
// or the rename fails, the temporary file is removed and rig::Error names `path`: a reader
// never sees a half-written result under the final name.
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

// Throws rig::Error naming `path` unless it is an existing readable regular file.
void requireReadableFile(const std::string& path);

}  // namespace rig
