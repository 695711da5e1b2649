// Small shared helpers of the driver interfaces: event names, LED pattern timing.
#include <cstdio>
#include <string>

#include "drivers/button.h"
#include "drivers/camera.h"
#include "drivers/led.h"
#include "drivers/usb_bus.h"

namespace rig::drivers {

void applyControlChanges(CameraControls& into, const CameraControls& changes) {
  if (changes.autoExposure) into.autoExposure = changes.autoExposure;
  if (changes.exposureTime100us) into.exposureTime100us = changes.exposureTime100us;
  if (changes.gain) into.gain = changes.gain;
  if (changes.autoWhiteBalance) into.autoWhiteBalance = changes.autoWhiteBalance;
  if (changes.whiteBalanceKelvin) into.whiteBalanceKelvin = changes.whiteBalanceKelvin;
}

const char* cameraEventName(CameraEvent::Kind kind) {
  switch (kind) {
    case CameraEvent::Kind::Unplugged:
      return "unplugged";
    case CameraEvent::Kind::Replugged:
      return "replugged";
    case CameraEvent::Kind::FramesDropped:
      return "frames-dropped";
    case CameraEvent::Kind::CorruptFrame:
      return "corrupt-frame";
  }
  return "unknown";
}

const char* buttonEventName(ButtonEvent::Kind kind) {
  switch (kind) {
    case ButtonEvent::Kind::Press:
      return "press";
    case ButtonEvent::Kind::Release:
      return "release";
    case ButtonEvent::Kind::LongPress:
      return "long-press";
  }
  return "unknown";
}

bool ledLitAt(const LedPattern& pattern, int64_t elapsedNs) {
  switch (pattern.kind) {
    case LedPattern::Kind::Off:
      return false;
    case LedPattern::Kind::On:
      return true;
    case LedPattern::Kind::Blink:
      if (pattern.periodNs <= 0) return pattern.onNs > 0;
      return (elapsedNs % pattern.periodNs) < pattern.onNs;
  }
  return false;
}

int64_t ledNextChangeNs(const LedPattern& pattern, int64_t elapsedNs) {
  if (pattern.kind != LedPattern::Kind::Blink || pattern.periodNs <= 0 || pattern.onNs <= 0 ||
      pattern.onNs >= pattern.periodNs) {
    return -1;
  }
  const int64_t cycleStart = elapsedNs - elapsedNs % pattern.periodNs;
  const int64_t phase = elapsedNs - cycleStart;
  return phase < pattern.onNs ? cycleStart + pattern.onNs : cycleStart + pattern.periodNs;
}

std::string UsbDeviceInfo::identityText() const {
  char ids[16];
  std::snprintf(ids, sizeof ids, "%04x:%04x", vendorId, productId);
  return std::string(ids) + " at " + portPath + (serial.empty() ? "" : " serial " + serial);
}

}  // namespace rig::drivers
