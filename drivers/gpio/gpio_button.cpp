// GpioButton: waits on the line's edge events and runs them through the debouncer.
#include "drivers/gpio/gpio_button.h"

#include <algorithm>
#include <cerrno>
#include <vector>

#include "drivers/log.h"

namespace rig::drivers {

GpioButton::GpioButton(std::unique_ptr<GpioInputLine> line, bool activeLow, DebounceConfig config,
                       Clock& clock)
    : line_(std::move(line)), activeLow_(activeLow), debouncer_(config), clock_(clock) {}

GpioButton::~GpioButton() {
  close();
}

int GpioButton::open() {
  close();
  if (int error = line_->request("rig-button", activeLow_)) {
    logError(errorText("button: cannot request " + line_->name(), error));
    return error;
  }
  const int level = line_->value();
  if (level < 0) {
    logError(errorText("button: cannot read " + line_->name(), level));
    line_->release();
    return level;
  }
  debouncer_.reset(level == 1, clock_.nowNs());
  ready_.clear();
  open_ = true;
  return 0;
}

void GpioButton::close() {
  if (open_) line_->release();
  open_ = false;
}

int GpioButton::drainEdges() {
  std::vector<ButtonEvent> out;
  for (;;) {
    GpioEdge edge;
    if (int error = line_->readEdge(edge)) return error;
    debouncer_.edge(edge.rising, edge.timestampNs, out);
    const int more = line_->waitEdge(0);
    if (more < 0) return more;
    if (more == 0) break;
  }
  ready_.insert(ready_.end(), out.begin(), out.end());
  return 0;
}

int GpioButton::waitEvent(ButtonEvent& event, int timeoutMs) {
  if (!open_) return -EBADF;
  const int64_t deadline = clock_.nowNs() + int64_t{std::max(timeoutMs, 0)} * 1000000;
  for (;;) {
    if (!ready_.empty()) {
      event = ready_.front();
      ready_.pop_front();
      return 0;
    }
    const int64_t now = clock_.nowNs();
    std::vector<ButtonEvent> settled;
    debouncer_.advance(now, settled);
    if (!settled.empty()) {
      ready_.insert(ready_.end(), settled.begin(), settled.end());
      continue;
    }
    if (now >= deadline) return -EAGAIN;
    int64_t wake = deadline;
    const int64_t next = debouncer_.nextDeadlineNs();
    if (next >= 0) wake = std::min(wake, next);
    const int ready = line_->waitEdge(std::max<int64_t>(wake - now, 0));
    if (ready < 0) {
      logError(errorText("button: waiting for an edge on " + line_->name(), ready));
      return ready;
    }
    if (ready > 0) {
      if (int error = drainEdges()) {
        logError(errorText("button: reading an edge on " + line_->name(), error));
        return error;
      }
    }
  }
}

}  // namespace rig::drivers
