// The time source drivers use, so tests can run device logic on a scripted clock.
#pragma once

#include <cstdint>

namespace rig::drivers {

class Clock {
 public:
  virtual ~Clock() = default;
  // CLOCK_MONOTONIC nanoseconds (or the fake's notion of them).
  virtual int64_t nowNs() const = 0;
  // Blocks until nowNs() >= deadlineNs; a fake clock just jumps there.
  virtual void sleepUntilNs(int64_t deadlineNs) = 0;
};

class MonotonicClock final : public Clock {
 public:
  int64_t nowNs() const override;
  void sleepUntilNs(int64_t deadlineNs) override;
};

// The process-wide real clock, for drivers constructed without one.
Clock& monotonicClock();

int64_t monotonicNowNs();

}  // namespace rig::drivers
