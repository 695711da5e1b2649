// A button that plays scripted presses (with contact bounce, long holds) through the real
// GpioButton debouncing, on a fake clock.
#pragma once

#include <memory>
#include <vector>

#include "drivers/button.h"
#include "drivers/fake/fake_clock.h"
#include "drivers/fake/fake_gpio.h"
#include "drivers/gpio/gpio_button.h"

namespace rig::drivers {

class ButtonScript {
 public:
  // A press at atNs held for holdNs. The contacts bounce for bounceNs on both the press and
  // the release: edges alternate every bounceStepNs until the bounce time is over.
  ButtonScript& press(int64_t atNs, int64_t holdNs, int64_t bounceNs = 0,
                      int64_t bounceStepNs = 500000);
  // A lone spike (noise on the line): active for widthNs, then back.
  ButtonScript& glitch(int64_t atNs, int64_t widthNs);
  std::vector<GpioEdge> edges() const;

 private:
  void bounce(int64_t atNs, bool toLevel, int64_t bounceNs, int64_t stepNs);
  std::vector<GpioEdge> edges_;
};

class ScriptedButton final : public Button {
 public:
  ScriptedButton(FakeClock& clock, const ButtonScript& script, DebounceConfig config = {});
  int open() override { return button_.open(); }
  void close() override { button_.close(); }
  int waitEvent(ButtonEvent& event, int timeoutMs) override {
    return button_.waitEvent(event, timeoutMs);
  }
  FakeGpioInputLine& line() { return *line_; }

 private:
  FakeGpioInputLine* line_;  // owned by button_
  GpioButton button_;
};

}  // namespace rig::drivers
