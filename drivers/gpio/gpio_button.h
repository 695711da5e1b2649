// The push button on a GPIO line: both-edge events, debounced, with long-press detection.
#pragma once

#include <deque>
#include <memory>

#include "drivers/button.h"
#include "drivers/clock.h"
#include "drivers/gpio/button_debouncer.h"
#include "drivers/gpio/gpio_line.h"

namespace rig::drivers {

class GpioButton final : public Button {
 public:
  // `clock` must tick in the same time base as the line's edge timestamps (CLOCK_MONOTONIC).
  GpioButton(std::unique_ptr<GpioInputLine> line, bool activeLow, DebounceConfig config = {},
             Clock& clock = monotonicClock());
  ~GpioButton() override;

  int open() override;
  void close() override;
  int waitEvent(ButtonEvent& event, int timeoutMs) override;

 private:
  // Reads every edge already queued, so none is judged settled while a later one waits.
  int drainEdges();

  std::unique_ptr<GpioInputLine> line_;
  bool activeLow_;
  ButtonDebouncer debouncer_;
  Clock& clock_;
  bool open_ = false;
  std::deque<ButtonEvent> ready_;
};

}  // namespace rig::drivers
