// The thin system interface to one GPIO line, so button and LED logic run against a fake.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace rig::drivers {

// One edge as the kernel reported it: the line's logical level after it and its timestamp.
struct GpioEdge {
  bool rising = false;      // logical level became active
  int64_t timestampNs = 0;  // kernel event timestamp, CLOCK_MONOTONIC
};

// An input line requested for both-edge events. All calls return 0 / a value, or -errno.
class GpioInputLine {
 public:
  virtual ~GpioInputLine() = default;
  // activeLow: the button pulls the line to ground (pull-up enabled), so "active" = pressed.
  virtual int request(const std::string& consumer, bool activeLow) = 0;
  virtual void release() = 0;
  // Logical level: 1 active, 0 inactive.
  virtual int value() = 0;
  // 1 when an edge is ready to read, 0 after timeoutNs without one.
  virtual int waitEdge(int64_t timeoutNs) = 0;
  virtual int readEdge(GpioEdge& edge) = 0;
  // "gpiochip0:17", for log messages.
  virtual std::string name() const = 0;
};

class GpioOutputLine {
 public:
  virtual ~GpioOutputLine() = default;
  virtual int request(const std::string& consumer, int initialValue) = 0;
  virtual void release() = 0;
  virtual int setValue(int value) = 0;
  virtual std::string name() const = 0;
};

// The libgpiod 1.6 implementations; `chip` is a name, path or number ("gpiochip0", "0").
// Nothing is opened until request().
std::unique_ptr<GpioInputLine> makeGpiodInputLine(const std::string& chip, unsigned offset);
std::unique_ptr<GpioOutputLine> makeGpiodOutputLine(const std::string& chip, unsigned offset);

}  // namespace rig::drivers
