// rig synth stereo consistency at the working resolution, 512x1024 (slow: label "slow").
#include <iostream>

#include <gtest/gtest.h>

#include "tests/synth/warp_score.h"

namespace rig::synth {
namespace {

TEST(SynthWarpFullSize, BottomWarpedThroughDepthReproducesTopAt512x1024) {
  SynthOptions options;
  options.seed = 7;
  options.baseline = 0.2;
  const SynthResult r = synthesize(options);
  const testing::WarpScore score = testing::warpBottomOntoTop(r, options.baseline);
  std::cout << "512x1024 warp mean abs error " << score.meanAbs << "/255 over "
            << score.visibleShare * 100 << "% visible pixels; render " << r.seconds.at("total")
            << " s\n";
  EXPECT_LT(score.meanAbs, 2.0);
}

}  // namespace
}  // namespace rig::synth
