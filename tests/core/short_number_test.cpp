// rig::shortNumber prints numbers as a user would type them.
#include "pipeline/core/short_number.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace {

TEST(ShortNumber, PrintsValuesAsAUserWouldTypeThem) {
  EXPECT_EQ(rig::shortNumber(0.25), "0.25");
  EXPECT_EQ(rig::shortNumber(1280), "1280");
  EXPECT_EQ(rig::shortNumber(-3.5), "-3.5");
  EXPECT_EQ(rig::shortNumber(1e20), "1e+20");
  EXPECT_EQ(rig::shortNumber(1e-9), "1e-09");
  EXPECT_EQ(rig::shortNumber(1e300), "1e+300");
  EXPECT_EQ(rig::shortNumber(2.0 / 3.0), "0.666667");
  EXPECT_EQ(rig::shortNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(rig::shortNumber(std::nan("")), "nan");
}

}  // namespace
