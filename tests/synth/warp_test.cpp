// rig synth stereo consistency: the bottom image warped through the ground-truth depth and the
// baseline reproduces the top image where the point is visible from both cameras.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "tests/synth/synth_fixture.h"
#include "tests/synth/warp_score.h"

namespace rig::synth {
namespace {

using testing::warpBottomOntoTop;
using testing::WarpScore;

TEST(SynthWarp, BottomWarpedThroughDepthReproducesTopAndZeroBaselineDoesNot) {
  const SynthResult& r = testing::sharedScene();
  const WarpScore score = warpBottomOntoTop(r, testing::kBaseline);
  RecordProperty("mean_abs_error_8bit", std::to_string(score.meanAbs));
  std::cout << "warp mean abs error " << score.meanAbs << "/255 over " << score.visibleShare * 100
            << "% visible pixels\n";
  EXPECT_LT(score.meanAbs, 2.0);
  EXPECT_GT(score.visibleShare, 0.8);
  // The same warp with no baseline must be clearly worse, or the check above proves nothing.
  const WarpScore wrong = warpBottomOntoTop(r, 0.0);
  EXPECT_GT(wrong.meanAbs, 1.5 * score.meanAbs);
}

}  // namespace
}  // namespace rig::synth
