// An LED that records its pattern timeline, so tests assert what the user would have seen.
#pragma once

#include <mutex>
#include <vector>

#include "drivers/clock.h"
#include "drivers/led.h"

namespace rig::drivers {

class RecordingLed final : public Led {
 public:
  struct Change {
    int64_t timestampNs;
    LedPattern pattern;
  };

  explicit RecordingLed(Clock& clock = monotonicClock()) : clock_(clock) {}
  int open() override;
  void close() override;
  int setPattern(const LedPattern& pattern) override;

  std::vector<Change> timeline() const;
  // The pattern in force at timestampNs (off before the first change).
  LedPattern patternAt(int64_t timestampNs) const;
  // Whether the LED was lit at timestampNs.
  bool litAt(int64_t timestampNs) const;

 private:
  Clock& clock_;
  mutable std::mutex mutex_;
  std::vector<Change> timeline_;
  bool open_ = false;
};

}  // namespace rig::drivers
