// CLOCK_MONOTONIC behind the Clock interface.
#include "drivers/clock.h"

#include <cerrno>
#include <ctime>

namespace rig::drivers {

int64_t monotonicNowNs() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return int64_t{now.tv_sec} * 1000000000 + now.tv_nsec;
}

int64_t MonotonicClock::nowNs() const {
  return monotonicNowNs();
}

void MonotonicClock::sleepUntilNs(int64_t deadlineNs) {
  timespec deadline{};
  deadline.tv_sec = deadlineNs / 1000000000;
  deadline.tv_nsec = deadlineNs % 1000000000;
  // Absolute sleeps do not drift when a signal interrupts and we retry.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
}

Clock& monotonicClock() {
  static MonotonicClock clock;
  return clock;
}

}  // namespace rig::drivers
