// The status LED on a GPIO output line, its blink patterns timed by a thread of its own.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "drivers/clock.h"
#include "drivers/gpio/gpio_line.h"
#include "drivers/led.h"

namespace rig::drivers {

class GpioLed final : public Led {
 public:
  explicit GpioLed(std::unique_ptr<GpioOutputLine> line);
  ~GpioLed() override;

  int open() override;
  void close() override;
  int setPattern(const LedPattern& pattern) override;

  // The last error the timer thread met writing the line (0 if none).
  int lastError() const;

 private:
  void run();

  std::unique_ptr<GpioOutputLine> line_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
  bool running_ = false;
  LedPattern pattern_;
  int64_t patternStartNs_ = 0;
  int lastError_ = 0;
};

}  // namespace rig::drivers
