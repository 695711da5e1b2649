// One small rendered scene shared by the synth tests (rendering it once keeps the suite fast).
#pragma once

#include "tools/synth/synth.h"

namespace rig::synth::testing {

constexpr double kBaseline = 0.2;

// Seed 7 at 128x256 with one probe at the top camera centre.
inline const SynthResult& sharedScene() {
  static const SynthResult result = [] {
    SynthOptions options;
    options.seed = 7;
    options.height = 128;
    options.width = 256;
    options.baseline = kBaseline;
    options.probes = {Eigen::Vector3d::Zero()};
    return synthesize(options);
  }();
  return result;
}

}  // namespace rig::synth::testing
