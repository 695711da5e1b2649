// The uint8 element-wise operations against real arithmetic and against their own reference.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "pipeline/rnnet/fixed_point.h"
#include "pipeline/rnnet/ops.h"

namespace rig::rnnet {
namespace {

Tensor randomQuantized(int h, int w, int c, QuantParams q, std::mt19937& rng) {
  Tensor t = Tensor::makeQuantized(h, w, c, q);
  std::uniform_int_distribution<int> d(0, 255);
  for (auto& v : t.u8) v = static_cast<uint8_t>(d(rng));
  return t;
}

TEST(RnnetOps, QuantizedAddTablePathEqualsDirectPath) {
  // Big tensors go through a 256x256 table, small ones compute directly: same bytes.
  std::mt19937 rng(1);
  Node n;
  n.op = OpType::Add;
  n.relu = true;
  n.outQ = {0.07f, 40};
  ThreadPool pool(2);
  const Tensor a = randomQuantized(64, 128, 40, {0.03f, 100}, rng);  // 327680 elements: table
  const Tensor b = randomQuantized(64, 128, 40, {0.05f, 20}, rng);
  const Tensor sum = add(a, b, n, pool);
  const fixed::AddParams p = fixed::makeAddParams(0.03, 100, 0.05, 20, 0.07, 40, true);
  for (size_t i = 0; i < sum.u8.size(); ++i)
    ASSERT_EQ(sum.u8[i], fixed::quantizedAdd(a.u8[i], b.u8[i], p)) << i;
}

TEST(RnnetOps, QuantizedAddSmallTensorPathEqualsDefinition) {
  std::mt19937 rng(4);
  Node n;
  n.op = OpType::Add;
  n.relu = false;
  n.outQ = {0.02f, 128};
  ThreadPool pool(1);
  const Tensor a = randomQuantized(9, 10, 3, {0.013f, 3}, rng);
  const Tensor b = randomQuantized(9, 10, 3, {0.029f, 250}, rng);
  const Tensor sum = add(a, b, n, pool);
  const fixed::AddParams p = fixed::makeAddParams(0.013f, 3, 0.029f, 250, 0.02f, 128, false);
  for (size_t i = 0; i < sum.u8.size(); ++i)
    ASSERT_EQ(sum.u8[i], fixed::quantizedAdd(a.u8[i], b.u8[i], p)) << i;
}

TEST(RnnetOps, QuantizedUpsampleIsTheRoundedBilinearValue) {
  std::mt19937 rng(2);
  ThreadPool pool(1);
  for (int factor : {2, 4}) {
    Node n;
    n.op = OpType::Upsample;
    n.factor = factor;
    const Tensor in = randomQuantized(3, 5, 2, {0.1f, 7}, rng);
    Tensor inFloat = dequantize(in);
    const Tensor up = upsample(in, n, pool);
    const Tensor upFloat = upsample(inFloat, n, pool);
    ASSERT_EQ(up.height, 3 * factor);
    ASSERT_EQ(up.width, 5 * factor);
    for (size_t i = 0; i < up.u8.size(); ++i) {
      const double real = upFloat.f[i] / 0.1 + 7;  // in quantized units
      EXPECT_LE(std::fabs(up.u8[i] - real), 0.5 + 1e-4) << "factor " << factor << " element " << i;
    }
  }
}

TEST(RnnetOps, SpecialisedTimesTwoUpsampleEqualsGenericPath) {
  std::mt19937 rng(3);
  ThreadPool pool(2);
  Node n;
  n.op = OpType::Upsample;
  n.factor = 2;
  for (const auto& size :
       {std::array<int, 3>{1, 1, 1}, {1, 2, 3}, {5, 7, 8}, {16, 32, 8}, {3, 9, 17}}) {
    const Tensor in = randomQuantized(size[0], size[1], size[2], {0.1f, 7}, rng);
    EXPECT_EQ(upsample(in, n, pool).u8, upsampleGeneric(in, n, pool).u8)
        << size[0] << "x" << size[1] << "x" << size[2];
  }
}

TEST(RnnetOps, MaxPoolWrapsAroundInWidth) {
  Node n;
  n.op = OpType::MaxPool;
  n.k = 3;
  n.stride = 2;
  n.pad = 1;
  Tensor in = Tensor::makeFloat(4, 8, 1);
  in.f[7] = 5.0f;  // row 0, last column: the neighbour of column 0 across the seam
  ThreadPool pool(1);
  const Tensor out = maxPool(in, n, pool);
  ASSERT_EQ(out.width, 4);
  EXPECT_EQ(out.f[0], 5.0f);  // output column 0 covers input columns -1, 0, 1
  EXPECT_EQ(out.f[3], 5.0f);  // output column 3 covers input columns 5, 6, 7
  EXPECT_EQ(out.f[1], 0.0f);
}

}  // namespace
}  // namespace rig::rnnet
