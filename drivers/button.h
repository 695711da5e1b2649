// The push-button interface: debounced presses, releases and long presses.
#pragma once

#include <cstdint>

namespace rig::drivers {

struct ButtonEvent {
  enum class Kind { Press, Release, LongPress };
  Kind kind = Kind::Press;
  // CLOCK_MONOTONIC nanoseconds of the edge that started this state (kernel event timestamp).
  int64_t timestampNs = 0;
};

const char* buttonEventName(ButtonEvent::Kind kind);

class Button {
 public:
  virtual ~Button() = default;
  virtual int open() = 0;
  virtual void close() = 0;
  // Waits at most timeoutMs for the next debounced event: 0 and fills `event`, -EAGAIN on
  // timeout, another -errno when the line failed.
  virtual int waitEvent(ButtonEvent& event, int timeoutMs) = 0;
};

}  // namespace rig::drivers
