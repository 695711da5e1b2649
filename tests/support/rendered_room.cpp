// A rig synth room rendered once for a test suite, and its capture.
#include "tests/support/rendered_room.h"

#include "pipeline/core/color.h"

namespace rig::test {
namespace {

synth::SynthResult render(int seed, int width, int height) {
  synth::SynthOptions options;
  options.seed = seed;
  options.width = width;
  options.height = height;
  return synth::synthesize(options);
}

}  // namespace

RenderedRoom::RenderedRoom(int seed, int width, int height) : room_(render(seed, width, height)) {}

process::Capture RenderedRoom::capture() const {
  process::Capture c;
  c.top = linearToSrgb8(room_.top.radiance * room_.exposure);
  c.bottom = linearToSrgb8(room_.bottom.radiance * room_.exposure);
  c.baseline = 0.2;
  return c;
}

}  // namespace rig::test
