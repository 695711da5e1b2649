// GpioLed: a thread sleeps until the pattern's next change and writes the line then.
#include "drivers/gpio/gpio_led.h"

#include <cerrno>
#include <chrono>

#include "drivers/log.h"

namespace rig::drivers {

GpioLed::GpioLed(std::unique_ptr<GpioOutputLine> line) : line_(std::move(line)) {}

GpioLed::~GpioLed() {
  close();
}

int GpioLed::open() {
  close();
  if (int error = line_->request("rig-led", 0)) {
    logError(errorText("led: cannot request " + line_->name(), error));
    return error;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = true;
    pattern_ = LedPattern::off();
    patternStartNs_ = monotonicNowNs();
    lastError_ = 0;
  }
  thread_ = std::thread([this] { run(); });
  return 0;
}

void GpioLed::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!running_) return;
    running_ = false;
  }
  changed_.notify_all();
  thread_.join();
  line_->release();
}

int GpioLed::setPattern(const LedPattern& pattern) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!running_) return -EBADF;
    pattern_ = pattern;
    patternStartNs_ = monotonicNowNs();
  }
  changed_.notify_all();
  return 0;
}

int GpioLed::lastError() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lastError_;
}

void GpioLed::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  int written = -1;
  while (running_) {
    const int64_t elapsed = monotonicNowNs() - patternStartNs_;
    const int lit = ledLitAt(pattern_, elapsed) ? 1 : 0;
    if (lit != written) {
      if (int error = line_->setValue(lit)) {
        if (error != lastError_) logError(errorText("led: cannot write " + line_->name(), error));
        lastError_ = error;
      } else {
        written = lit;
      }
    }
    const int64_t next = ledNextChangeNs(pattern_, elapsed);
    const LedPattern current = pattern_;
    const int64_t start = patternStartNs_;
    auto interrupted = [&] { return !running_ || pattern_ != current || patternStartNs_ != start; };
    if (next < 0) {
      changed_.wait(lock, interrupted);
    } else {
      changed_.wait_for(lock, std::chrono::nanoseconds(next - elapsed), interrupted);
    }
  }
  // A closed LED is dark.
  if (written != 0) line_->setValue(0);
}

}  // namespace rig::drivers
