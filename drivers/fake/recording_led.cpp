// RecordingLed: the timeline of patterns set, and the level they imply at any time.
#include "drivers/fake/recording_led.h"

#include <cerrno>

namespace rig::drivers {

int RecordingLed::open() {
  std::lock_guard<std::mutex> lock(mutex_);
  open_ = true;
  return 0;
}

void RecordingLed::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (open_) timeline_.push_back({clock_.nowNs(), LedPattern::off()});
  open_ = false;
}

int RecordingLed::setPattern(const LedPattern& pattern) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!open_) return -EBADF;
  timeline_.push_back({clock_.nowNs(), pattern});
  return 0;
}

std::vector<RecordingLed::Change> RecordingLed::timeline() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return timeline_;
}

LedPattern RecordingLed::patternAt(int64_t timestampNs) const {
  std::lock_guard<std::mutex> lock(mutex_);
  LedPattern pattern = LedPattern::off();
  for (const Change& change : timeline_) {
    if (change.timestampNs > timestampNs) break;
    pattern = change.pattern;
  }
  return pattern;
}

bool RecordingLed::litAt(int64_t timestampNs) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Change* current = nullptr;
  for (const Change& change : timeline_) {
    if (change.timestampNs > timestampNs) break;
    current = &change;
  }
  return current && ledLitAt(current->pattern, timestampNs - current->timestampNs);
}

}  // namespace rig::drivers
