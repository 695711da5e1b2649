// Scripted presses turned into raw edges for the fake GPIO line.
#include "drivers/fake/scripted_button.h"

#include <algorithm>

namespace rig::drivers {

void ButtonScript::bounce(int64_t atNs, bool toLevel, int64_t bounceNs, int64_t stepNs) {
  // The first edge goes to the new level, then the contacts chatter, ending on the new level.
  bool level = toLevel;
  int64_t t = atNs;
  edges_.push_back({level, t});
  if (bounceNs <= 0 || stepNs <= 0) return;
  while (t + stepNs <= atNs + bounceNs) {
    t += stepNs;
    level = !level;
    edges_.push_back({level, t});
  }
  if (level != toLevel) edges_.push_back({toLevel, t + stepNs / 2});
}

ButtonScript& ButtonScript::press(int64_t atNs, int64_t holdNs, int64_t bounceNs,
                                  int64_t bounceStepNs) {
  bounce(atNs, true, bounceNs, bounceStepNs);
  bounce(atNs + holdNs, false, bounceNs, bounceStepNs);
  return *this;
}

ButtonScript& ButtonScript::glitch(int64_t atNs, int64_t widthNs) {
  edges_.push_back({true, atNs});
  edges_.push_back({false, atNs + widthNs});
  return *this;
}

std::vector<GpioEdge> ButtonScript::edges() const {
  std::vector<GpioEdge> sorted = edges_;
  std::stable_sort(sorted.begin(), sorted.end(), [](const GpioEdge& a, const GpioEdge& b) {
    return a.timestampNs < b.timestampNs;
  });
  return sorted;
}

namespace {
std::unique_ptr<FakeGpioInputLine> makeLine(FakeClock& clock, const ButtonScript& script,
                                            FakeGpioInputLine*& raw) {
  auto line = std::make_unique<FakeGpioInputLine>(clock, script.edges());
  raw = line.get();
  return line;
}
}  // namespace

ScriptedButton::ScriptedButton(FakeClock& clock, const ButtonScript& script, DebounceConfig config)
    : line_(nullptr), button_(makeLine(clock, script, line_), true, config, clock) {}

}  // namespace rig::drivers
