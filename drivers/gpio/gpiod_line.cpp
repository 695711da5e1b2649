// GPIO lines through the libgpiod 1.6 C API: both-edge events with kernel timestamps, outputs.
#include <gpiod.h>

#include <cerrno>
#include <ctime>

#include "drivers/c_handle.h"
#include "drivers/gpio/gpio_line.h"

namespace rig::drivers {
namespace {

using ChipHandle = CHandle<gpiod_chip, gpiod_chip_close>;

// Opens the chip and looks up the line; the chip owns the line, so both are kept together.
int openLine(const std::string& chipName, unsigned offset, ChipHandle& chip, gpiod_line*& line) {
  chip.reset(gpiod_chip_open_lookup(chipName.c_str()));
  if (!chip) return errno ? -errno : -ENODEV;
  line = gpiod_chip_get_line(chip.get(), offset);
  if (!line) {
    const int error = errno ? -errno : -EINVAL;
    chip.reset();
    return error;
  }
  return 0;
}

class GpiodInputLine final : public GpioInputLine {
 public:
  GpiodInputLine(std::string chip, unsigned offset) : chipName_(std::move(chip)), offset_(offset) {}
  ~GpiodInputLine() override { release(); }

  int request(const std::string& consumer, bool activeLow) override {
    release();
    if (int error = openLine(chipName_, offset_, chip_, line_)) return error;
    const int flags =
        activeLow ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW | GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP
                  : GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN;
    if (gpiod_line_request_both_edges_events_flags(line_, consumer.c_str(), flags) < 0) {
      const int error = -errno;
      line_ = nullptr;
      chip_.reset();
      return error;
    }
    return 0;
  }

  void release() override {
    if (line_) gpiod_line_release(line_);
    line_ = nullptr;
    chip_.reset();
  }

  int value() override {
    if (!line_) return -EBADF;
    const int level = gpiod_line_get_value(line_);
    return level < 0 ? -errno : level;
  }

  int waitEdge(int64_t timeoutNs) override {
    if (!line_) return -EBADF;
    if (timeoutNs < 0) timeoutNs = 0;
    timespec timeout{};
    timeout.tv_sec = timeoutNs / 1000000000;
    timeout.tv_nsec = timeoutNs % 1000000000;
    const int ready = gpiod_line_event_wait(line_, &timeout);
    return ready < 0 ? -errno : ready;
  }

  int readEdge(GpioEdge& edge) override {
    if (!line_) return -EBADF;
    gpiod_line_event event{};
    if (gpiod_line_event_read(line_, &event) < 0) return -errno;
    // The kernel reports events in logical terms once ACTIVE_LOW is requested, and stamps them
    // with CLOCK_MONOTONIC (the default of the v1 uAPI since Linux 5.7).
    edge.rising = event.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
    edge.timestampNs = int64_t{event.ts.tv_sec} * 1000000000 + event.ts.tv_nsec;
    return 0;
  }

  std::string name() const override { return chipName_ + ":" + std::to_string(offset_); }

 private:
  std::string chipName_;
  unsigned offset_;
  ChipHandle chip_;
  gpiod_line* line_ = nullptr;
};

class GpiodOutputLine final : public GpioOutputLine {
 public:
  GpiodOutputLine(std::string chip, unsigned offset)
      : chipName_(std::move(chip)), offset_(offset) {}
  ~GpiodOutputLine() override { release(); }

  int request(const std::string& consumer, int initialValue) override {
    release();
    if (int error = openLine(chipName_, offset_, chip_, line_)) return error;
    if (gpiod_line_request_output_flags(line_, consumer.c_str(), 0, initialValue) < 0) {
      const int error = -errno;
      line_ = nullptr;
      chip_.reset();
      return error;
    }
    return 0;
  }

  void release() override {
    if (line_) gpiod_line_release(line_);
    line_ = nullptr;
    chip_.reset();
  }

  int setValue(int value) override {
    if (!line_) return -EBADF;
    return gpiod_line_set_value(line_, value) < 0 ? -errno : 0;
  }

  std::string name() const override { return chipName_ + ":" + std::to_string(offset_); }

 private:
  std::string chipName_;
  unsigned offset_;
  ChipHandle chip_;
  gpiod_line* line_ = nullptr;
};

}  // namespace

std::unique_ptr<GpioInputLine> makeGpiodInputLine(const std::string& chip, unsigned offset) {
  return std::make_unique<GpiodInputLine>(chip, offset);
}

std::unique_ptr<GpioOutputLine> makeGpiodOutputLine(const std::string& chip, unsigned offset) {
  return std::make_unique<GpiodOutputLine>(chip, offset);
}

}  // namespace rig::drivers
