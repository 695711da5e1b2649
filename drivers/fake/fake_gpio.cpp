// The fake GPIO lines: scripted edges in, recorded writes out.
#include "drivers/fake/fake_gpio.h"

#include <cerrno>

namespace rig::drivers {

FakeGpioInputLine::FakeGpioInputLine(FakeClock& clock, std::vector<GpioEdge> edges,
                                     bool initialLevel)
    : clock_(clock), edges_(std::move(edges)), initialLevel_(initialLevel) {}

int FakeGpioInputLine::failure() const {
  if (!requested_) return -EBADF;
  if (failFromNs_ >= 0 && clock_.nowNs() >= failFromNs_) return failError_;
  return 0;
}

int FakeGpioInputLine::request(const std::string&, bool) {
  requested_ = true;
  // Edges from before the request are not delivered; the level still reflects them.
  while (next_ < edges_.size() && edges_[next_].timestampNs < clock_.nowNs()) ++next_;
  return 0;
}

int FakeGpioInputLine::value() {
  if (int error = failure()) return error;
  bool level = initialLevel_;
  for (const GpioEdge& edge : edges_) {
    if (edge.timestampNs > clock_.nowNs()) break;
    level = edge.rising;
  }
  return level ? 1 : 0;
}

int FakeGpioInputLine::waitEdge(int64_t timeoutNs) {
  if (int error = failure()) return error;
  const int64_t deadline = clock_.nowNs() + timeoutNs;
  if (failFromNs_ >= 0 && failFromNs_ <= deadline &&
      (next_ >= edges_.size() || failFromNs_ < edges_[next_].timestampNs)) {
    clock_.sleepUntilNs(failFromNs_);
    return failError_;
  }
  if (next_ < edges_.size() && edges_[next_].timestampNs <= deadline) {
    clock_.sleepUntilNs(edges_[next_].timestampNs);
    return 1;
  }
  clock_.sleepUntilNs(deadline);
  return 0;
}

int FakeGpioInputLine::readEdge(GpioEdge& edge) {
  if (int error = failure()) return error;
  if (next_ >= edges_.size() || edges_[next_].timestampNs > clock_.nowNs()) return -EAGAIN;
  edge = edges_[next_++];
  return 0;
}

void FakeGpioInputLine::failFrom(int64_t timestampNs, int error) {
  failFromNs_ = timestampNs;
  failError_ = error;
}

int FakeGpioOutputLine::request(const std::string&, int initialValue) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) return error_;
  requested_ = true;
  value_ = initialValue;
  return 0;
}

void FakeGpioOutputLine::release() {
  std::lock_guard<std::mutex> lock(mutex_);
  requested_ = false;
}

int FakeGpioOutputLine::setValue(int value) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!requested_) return -EBADF;
  if (error_) return error_;
  value_ = value;
  writes_.push_back({value, monotonicNowNs()});
  return 0;
}

std::vector<FakeGpioOutputLine::Write> FakeGpioOutputLine::writes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writes_;
}

int FakeGpioOutputLine::value() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return value_;
}

bool FakeGpioOutputLine::requested() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return requested_;
}

void FakeGpioOutputLine::failWith(int error) {
  std::lock_guard<std::mutex> lock(mutex_);
  error_ = error;
}

}  // namespace rig::drivers
