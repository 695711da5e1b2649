// The status LED interface and its patterns (on, off, blinking at several rates).
#pragma once

#include <cstdint>

namespace rig::drivers {

struct LedPattern {
  enum class Kind { Off, On, Blink };
  Kind kind = Kind::Off;
  int64_t periodNs = 0;  // Blink: one on+off cycle
  int64_t onNs = 0;      // Blink: lit part of the cycle, from its start

  static LedPattern off() { return {}; }
  static LedPattern on() { return {Kind::On, 0, 0}; }
  static LedPattern blink(int64_t periodNs, int64_t onNs) { return {Kind::Blink, periodNs, onNs}; }
  // The rates the daemon uses: busy (1 Hz), attention (4 Hz), error (a short flash every 2 s).
  static LedPattern slowBlink() { return blink(1000000000, 500000000); }
  static LedPattern fastBlink() { return blink(250000000, 125000000); }
  static LedPattern errorFlash() { return blink(2000000000, 100000000); }

  bool operator==(const LedPattern& other) const {
    return kind == other.kind && periodNs == other.periodNs && onNs == other.onNs;
  }
  bool operator!=(const LedPattern& other) const { return !(*this == other); }
};

// Whether `pattern`, started at time 0, is lit `elapsedNs` later.
bool ledLitAt(const LedPattern& pattern, int64_t elapsedNs);
// When, after `elapsedNs`, the LED next changes; -1 when it never does.
int64_t ledNextChangeNs(const LedPattern& pattern, int64_t elapsedNs);

class Led {
 public:
  virtual ~Led() = default;
  virtual int open() = 0;
  virtual void close() = 0;
  // Starts `pattern` now (a blink starts with its lit part).
  virtual int setPattern(const LedPattern& pattern) = 0;
};

}  // namespace rig::drivers
