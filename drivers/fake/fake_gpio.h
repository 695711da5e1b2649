// Fake GPIO lines: an input that replays scripted edges on a FakeClock, an output that records.
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "drivers/fake/fake_clock.h"
#include "drivers/gpio/gpio_line.h"

namespace rig::drivers {

// Waiting advances the fake clock to the next scripted edge (or to the timeout), so a test of
// seconds of button presses runs in microseconds, with the real debouncing code.
class FakeGpioInputLine final : public GpioInputLine {
 public:
  // `edges` in time order; `initialLevel` is the logical level before the first one.
  FakeGpioInputLine(FakeClock& clock, std::vector<GpioEdge> edges, bool initialLevel = false);

  int request(const std::string& consumer, bool activeLow) override;
  void release() override { requested_ = false; }
  int value() override;
  int waitEdge(int64_t timeoutNs) override;
  int readEdge(GpioEdge& edge) override;
  std::string name() const override { return "fake-gpio:0"; }

  // From `timestampNs` on, every call fails with `error` (a chip that went away).
  void failFrom(int64_t timestampNs, int error);
  bool requested() const { return requested_; }

 private:
  int failure() const;

  FakeClock& clock_;
  std::vector<GpioEdge> edges_;
  size_t next_ = 0;
  bool initialLevel_;
  bool requested_ = false;
  int64_t failFromNs_ = -1;
  int failError_ = 0;
};

// Records every value written with the (real) time of the write.
class FakeGpioOutputLine final : public GpioOutputLine {
 public:
  struct Write {
    int value;
    int64_t timestampNs;
  };

  int request(const std::string& consumer, int initialValue) override;
  void release() override;
  int setValue(int value) override;
  std::string name() const override { return "fake-gpio:1"; }

  std::vector<Write> writes() const;
  int value() const;
  bool requested() const;
  void failWith(int error);

 private:
  mutable std::mutex mutex_;
  std::vector<Write> writes_;
  int value_ = 0;
  bool requested_ = false;
  int error_ = 0;
};

}  // namespace rig::drivers
