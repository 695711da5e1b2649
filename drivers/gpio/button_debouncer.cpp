// Debouncing on kernel edge timestamps: a level is accepted once it has been quiet for settleNs.
#include "drivers/gpio/button_debouncer.h"

namespace rig::drivers {

void ButtonDebouncer::reset(bool pressed, int64_t nowNs) {
  stable_ = raw_ = pressed;
  pending_ = false;
  lastEdgeNs_ = transitionStartNs_ = nowNs;
  pressStartNs_ = nowNs;
  // A button already held when we start is not a press we saw begin: no long press for it.
  longReported_ = true;
}

void ButtonDebouncer::edge(bool pressed, int64_t timestampNs, std::vector<ButtonEvent>& out) {
  // Whatever settled before this edge happened first.
  advance(timestampNs, out);
  raw_ = pressed;
  lastEdgeNs_ = timestampNs;
  if (!pending_ && raw_ != stable_) {
    pending_ = true;
    transitionStartNs_ = timestampNs;
  }
}

bool ButtonDebouncer::longPressBlocked() const {
  // A transition that began before the long-press moment may turn out to be the release.
  return pending_ && transitionStartNs_ <= pressStartNs_ + config_.longPressNs;
}

void ButtonDebouncer::advance(int64_t nowNs, std::vector<ButtonEvent>& out) {
  for (;;) {
    const int64_t longAt = pressStartNs_ + config_.longPressNs;
    if (stable_ && !longReported_ && nowNs >= longAt && !longPressBlocked()) {
      out.push_back({ButtonEvent::Kind::LongPress, longAt});
      longReported_ = true;
      continue;
    }
    if (pending_ && nowNs >= lastEdgeNs_ + config_.settleNs) {
      pending_ = false;
      if (raw_ != stable_) {
        stable_ = raw_;
        out.push_back(
            {stable_ ? ButtonEvent::Kind::Press : ButtonEvent::Kind::Release, transitionStartNs_});
        if (stable_) {
          pressStartNs_ = transitionStartNs_;
          longReported_ = false;
        }
      }
      continue;
    }
    return;
  }
}

int64_t ButtonDebouncer::nextDeadlineNs() const {
  int64_t next = -1;
  if (pending_) next = lastEdgeNs_ + config_.settleNs;
  if (stable_ && !longReported_ && !longPressBlocked()) {
    const int64_t longAt = pressStartNs_ + config_.longPressNs;
    if (next < 0 || longAt < next) next = longAt;
  }
  return next;
}

}  // namespace rig::drivers
