// A rig synth room rendered once for a test suite, and the capture `rig process` takes from it.
#pragma once

#include <memory>

#include "pipeline/process/process.h"
#include "tools/synth/synth.h"

namespace rig::test {

// Renders room `seed` at width x height (rig synth's defaults otherwise); capture() gives its
// top and bottom images as the 8-bit sRGB a camera would deliver, baseline 0.2 m.
class RenderedRoom {
 public:
  RenderedRoom(int seed, int width, int height);
  const synth::SynthResult& room() const { return room_; }
  process::Capture capture() const;

 private:
  synth::SynthResult room_;
};

}  // namespace rig::test
