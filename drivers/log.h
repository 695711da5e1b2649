// Driver log: the callers of low-level wrappers report failures here with their context.
#pragma once

#include <functional>
#include <string>

namespace rig::drivers {

enum class LogLevel { Info, Warning, Error };

using LogSink = std::function<void(LogLevel, const std::string&)>;

// Replaces where messages go (stderr by default); returns the previous sink. Tests capture
// messages with it to check that a failure was reported with its context.
LogSink setLogSink(LogSink sink);

void log(LogLevel level, const std::string& message);
inline void logError(const std::string& message) {
  log(LogLevel::Error, message);
}
inline void logWarning(const std::string& message) {
  log(LogLevel::Warning, message);
}
inline void logInfo(const std::string& message) {
  log(LogLevel::Info, message);
}

// "message: strerror(-error)" for an error returned as -errno.
std::string errorText(const std::string& message, int negativeErrno);

}  // namespace rig::drivers
