// Button debouncing and long-press detection on edge timestamps: pure logic, no I/O.
#pragma once

#include <cstdint>
#include <vector>

#include "drivers/button.h"

namespace rig::drivers {

struct DebounceConfig {
  // A level counts once the line has had no edge for this long (contacts bounce for 1-10 ms).
  int64_t settleNs = 20000000;
  // Held this long (from the press edge) is a long press; reported once per press.
  int64_t longPressNs = 1500000000;
};

// Fed with the raw edges in time order and with the passing time, it emits Press / Release
// stamped with the first edge of the transition (so bouncing does not delay the timestamp),
// and LongPress stamped with press time + longPressNs. A burst of edges that ends on the level
// it started from is a glitch and emits nothing.
class ButtonDebouncer {
 public:
  explicit ButtonDebouncer(DebounceConfig config = {}) : config_(config) {}

  // Starts from a known level (read from the line when it is requested).
  void reset(bool pressed, int64_t nowNs);
  // One raw edge: the level after it, at timestampNs (not earlier than the previous edge).
  void edge(bool pressed, int64_t timestampNs, std::vector<ButtonEvent>& out);
  // Emits what has settled by nowNs.
  void advance(int64_t nowNs, std::vector<ButtonEvent>& out);
  // The next time advance() can emit something without a further edge; -1 when none.
  int64_t nextDeadlineNs() const;

  bool pressed() const { return stable_; }

 private:
  bool longPressBlocked() const;

  DebounceConfig config_;
  bool stable_ = false;
  bool raw_ = false;
  bool pending_ = false;
  int64_t transitionStartNs_ = 0;
  int64_t lastEdgeNs_ = 0;
  int64_t pressStartNs_ = 0;
  bool longReported_ = true;
};

}  // namespace rig::drivers
