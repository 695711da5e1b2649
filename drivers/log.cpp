// The driver log sink: stderr unless a caller installs another one.
#include "drivers/log.h"

#include <cstring>
#include <iostream>
#include <mutex>

namespace rig::drivers {
namespace {

std::mutex& sinkMutex() {
  static std::mutex mutex;
  return mutex;
}

LogSink& currentSink() {
  static LogSink sink = [](LogLevel level, const std::string& message) {
    static const char* const kNames[] = {"info", "warning", "error"};
    std::cerr << "drivers " << kNames[static_cast<int>(level)] << ": " << message << "\n";
  };
  return sink;
}

}  // namespace

LogSink setLogSink(LogSink sink) {
  std::lock_guard<std::mutex> lock(sinkMutex());
  LogSink previous = std::move(currentSink());
  currentSink() = std::move(sink);
  return previous;
}

void log(LogLevel level, const std::string& message) {
  std::lock_guard<std::mutex> lock(sinkMutex());
  if (currentSink()) currentSink()(level, message);
}

std::string errorText(const std::string& message, int negativeErrno) {
  return message + ": " + std::strerror(-negativeErrno);
}

}  // namespace rig::drivers
