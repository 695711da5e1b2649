// GPIO lines through the libgpiod 1.6 C API: both-edge events with kernel timestamps, outputs.
#include <gpiod.h>

#include <cerrno>
#include <ctime>

#include "drivers/c_handle.h"
#include "drivers/gpio/gpio_line.h"

namespace rig::drivers {
namespace {

using ChipHandle = CHandle<gpiod_chip, gpiod_chip_close>;

// One requested line and the chip that owns it (the chip must outlive the line), shared by the
// input and output wrappers: open, request with `how`, release.
class RequestedLine {
 public:
  RequestedLine(std::string chip, unsigned offset) : chipName_(std::move(chip)), offset_(offset) {}
  ~RequestedLine() { release(); }

  // `how` makes the gpiod request on the looked-up line and returns < 0 with errno on failure.
  template <typename Request>
  int request(const Request& how) {
    release();
    chip_.reset(gpiod_chip_open_lookup(chipName_.c_str()));
    if (!chip_) return errno ? -errno : -ENODEV;
    gpiod_line* line = gpiod_chip_get_line(chip_.get(), offset_);
    if (!line) {
      const int error = errno ? -errno : -EINVAL;
      chip_.reset();
      return error;
    }
    if (how(line) < 0) {
      const int error = -errno;
      chip_.reset();
      return error;
    }
    line_ = line;
    return 0;
  }

  void release() {
    if (line_) gpiod_line_release(line_);
    line_ = nullptr;
    chip_.reset();
  }

  gpiod_line* get() const { return line_; }
  std::string name() const { return chipName_ + ":" + std::to_string(offset_); }

 private:
  std::string chipName_;
  unsigned offset_;
  ChipHandle chip_;
  gpiod_line* line_ = nullptr;
};

class GpiodInputLine final : public GpioInputLine {
 public:
  GpiodInputLine(std::string chip, unsigned offset) : line_(std::move(chip), offset) {}

  int request(const std::string& consumer, bool activeLow) override {
    const int flags =
        activeLow ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW | GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP
                  : GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN;
    return line_.request([&](gpiod_line* line) {
      return gpiod_line_request_both_edges_events_flags(line, consumer.c_str(), flags);
    });
  }

  void release() override { line_.release(); }

  int value() override {
    if (!line_.get()) return -EBADF;
    const int level = gpiod_line_get_value(line_.get());
    return level < 0 ? -errno : level;
  }

  int waitEdge(int64_t timeoutNs) override {
    if (!line_.get()) return -EBADF;
    if (timeoutNs < 0) timeoutNs = 0;
    timespec timeout{};
    timeout.tv_sec = timeoutNs / 1000000000;
    timeout.tv_nsec = timeoutNs % 1000000000;
    const int ready = gpiod_line_event_wait(line_.get(), &timeout);
    return ready < 0 ? -errno : ready;
  }

  int readEdge(GpioEdge& edge) override {
    if (!line_.get()) return -EBADF;
    gpiod_line_event event{};
    if (gpiod_line_event_read(line_.get(), &event) < 0) return -errno;
    // The kernel reports events in logical terms once ACTIVE_LOW is requested, and stamps them
    // with CLOCK_MONOTONIC (the default of the v1 uAPI since Linux 5.7).
    edge.rising = event.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
    edge.timestampNs = int64_t{event.ts.tv_sec} * 1000000000 + event.ts.tv_nsec;
    return 0;
  }

  std::string name() const override { return line_.name(); }

 private:
  RequestedLine line_;
};

class GpiodOutputLine final : public GpioOutputLine {
 public:
  GpiodOutputLine(std::string chip, unsigned offset) : line_(std::move(chip), offset) {}

  int request(const std::string& consumer, int initialValue) override {
    return line_.request([&](gpiod_line* line) {
      return gpiod_line_request_output_flags(line, consumer.c_str(), 0, initialValue);
    });
  }

  void release() override { line_.release(); }

  int setValue(int value) override {
    if (!line_.get()) return -EBADF;
    return gpiod_line_set_value(line_.get(), value) < 0 ? -errno : 0;
  }

  std::string name() const override { return line_.name(); }

 private:
  RequestedLine line_;
};

}  // namespace

std::unique_ptr<GpioInputLine> makeGpiodInputLine(const std::string& chip, unsigned offset) {
  return std::make_unique<GpiodInputLine>(chip, offset);
}

std::unique_ptr<GpioOutputLine> makeGpiodOutputLine(const std::string& chip, unsigned offset) {
  return std::make_unique<GpiodOutputLine>(chip, offset);
}

}  // namespace rig::drivers
