// A clock that only moves when told to (or when a fake device waits), for deterministic tests.
#pragma once

#include <atomic>

#include "drivers/clock.h"

namespace rig::drivers {

class FakeClock final : public Clock {
 public:
  explicit FakeClock(int64_t startNs = 1000000000) : now_(startNs) {}
  int64_t nowNs() const override { return now_.load(); }
  void sleepUntilNs(int64_t deadlineNs) override {
    int64_t now = now_.load();
    while (deadlineNs > now && !now_.compare_exchange_weak(now, deadlineNs)) {
    }
  }
  void advanceNs(int64_t deltaNs) { now_ += deltaNs; }

 private:
  std::atomic<int64_t> now_;
};

}  // namespace rig::drivers
