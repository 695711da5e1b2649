// Every SIMD int8 kernel against the scalar reference, bit for bit, on random odd shapes:
// the raw matrix products and whole int8 convolutions (padding, strides, requantization).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "pipeline/rnnet/conv.h"
#include "pipeline/rnnet/fixed_point.h"
#include "pipeline/rnnet/int8_kernel.h"

namespace rig::rnnet {
namespace {

std::vector<uint8_t> randomBytes(size_t n, std::mt19937& rng) {
  std::uniform_int_distribution<int> d(0, 255);
  std::vector<uint8_t> v(n);
  for (auto& x : v) x = static_cast<uint8_t>(d(rng));
  return v;
}

std::vector<int8_t> randomWeights(size_t n, std::mt19937& rng) {
  std::uniform_int_distribution<int> d(-127, 127);
  std::vector<int8_t> v(n);
  for (auto& x : v) x = static_cast<int8_t>(d(rng));
  return v;
}

std::vector<int32_t> runGemm(const Int8Kernel& kernel, const std::vector<int8_t>& w, int cout,
                             int depth, const std::vector<uint8_t>& a, int rows) {
  PackedWeights packed;
  kernel.pack(w.data(), cout, depth, packed);
  EXPECT_EQ(packed.paddedDepth % kernel.depthAlign, 0);
  EXPECT_GE(packed.paddedDepth, depth);
  std::vector<uint8_t> padded(static_cast<size_t>(rows) * packed.paddedDepth, 0);
  for (int r = 0; r < rows; ++r)
    std::copy(a.begin() + static_cast<long>(r) * depth,
              a.begin() + static_cast<long>(r + 1) * depth,
              padded.begin() + static_cast<long>(r) * packed.paddedDepth);
  std::vector<int32_t> acc(static_cast<size_t>(rows) * cout, -1);
  kernel.gemm(padded.data(), rows, packed, acc.data());
  return acc;
}

TEST(RnnetKernels, ScalarIsAlwaysAvailableAndFirst) {
  const auto kernels = availableKernels();
  ASSERT_FALSE(kernels.empty());
  EXPECT_STREQ(kernels.front()->name, "scalar");
  std::string names;
  for (const Int8Kernel* k : kernels) names += std::string(" ") + k->name;
  std::printf("int8 kernels on this machine:%s\n", names.c_str());
#if defined(__x86_64__)
  // The x86 SIMD kernels must not silently drop out of the build where the CPU has them.
  if (__builtin_cpu_supports("avx2")) {
    EXPECT_NE(findKernel(KernelChoice::Avx2), nullptr);
  }
  if (__builtin_cpu_supports("avx512vnni") && __builtin_cpu_supports("avx512bw")) {
    EXPECT_NE(findKernel(KernelChoice::Avx512Vnni), nullptr);
  }
#endif
  EXPECT_NE(findKernel(KernelChoice::Auto), nullptr);
  EXPECT_THROW(parseKernelChoice("sse9"), std::exception);
}

TEST(RnnetKernels, ScalarGemmMatchesDirectSum) {
  std::mt19937 rng(1);
  const int rows = 3, cout = 5, depth = 7;
  const auto a = randomBytes(rows * depth, rng);
  const auto w = randomWeights(cout * depth, rng);
  const auto acc = runGemm(scalarKernel(), w, cout, depth, a, rows);
  for (int r = 0; r < rows; ++r)
    for (int o = 0; o < cout; ++o) {
      int32_t sum = 0;
      for (int k = 0; k < depth; ++k) sum += a[r * depth + k] * w[o * depth + k];
      EXPECT_EQ(acc[r * cout + o], sum);
    }
}

TEST(RnnetKernels, SimdGemmsAreBitExactOnOddShapes) {
  std::mt19937 rng(2);
  const int shapes[][3] = {{1, 1, 1},    {1, 3, 4},     {2, 5, 7},   {7, 16, 9},
                           {13, 17, 36}, {12, 8, 196},  {6, 32, 72}, {25, 33, 147},
                           {31, 3, 288}, {64, 64, 576}, {5, 48, 15}, {19, 100, 45}};
  for (const Int8Kernel* kernel : availableKernels()) {
    for (const auto& s : shapes) {
      const int rows = s[0], cout = s[1], depth = s[2];
      const auto a = randomBytes(static_cast<size_t>(rows) * depth, rng);
      const auto w = randomWeights(static_cast<size_t>(cout) * depth, rng);
      EXPECT_EQ(runGemm(*kernel, w, cout, depth, a, rows),
                runGemm(scalarKernel(), w, cout, depth, a, rows))
          << kernel->name << " rows " << rows << " cout " << cout << " depth " << depth;
    }
  }
}

TEST(RnnetKernels, SimdGemmsAreBitExactAtExtremeValues) {
  for (const Int8Kernel* kernel : availableKernels()) {
    const int rows = 9, cout = 19, depth = 4608;  // a 3x3x512 patch: the largest sums
    const std::vector<uint8_t> a(static_cast<size_t>(rows) * depth, 255);
    std::vector<int8_t> w(static_cast<size_t>(cout) * depth, 127);
    for (size_t i = 0; i < w.size(); i += 3) w[i] = -127;
    EXPECT_EQ(runGemm(*kernel, w, cout, depth, a, rows),
              runGemm(scalarKernel(), w, cout, depth, a, rows))
        << kernel->name;
  }
}

TEST(RnnetKernels, VectorRequantizationIsBitExact) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int32_t> anyValue(std::numeric_limits<int32_t>::min() / 2,
                                                  std::numeric_limits<int32_t>::max() / 2);
  std::uniform_int_distribution<int32_t> smallValue(-300000, 300000);
  std::uniform_real_distribution<double> exponent(-20,
                                                  3);  // multipliers 1e-6 .. 8 (left shifts too)
  for (int cout : {1, 3, 8, 16, 17, 24, 32, 64}) {
    std::vector<int32_t> bias, multiplier, shift;
    for (int c = 0; c < cout; ++c) {
      const fixed::QuantizedMultiplier m = fixed::quantizeMultiplier(std::pow(2.0, exponent(rng)));
      bias.push_back(smallValue(rng));
      multiplier.push_back(m.multiplier);
      shift.push_back(m.shift);
    }
    for (int32_t lo : {0, 77}) {
      const RequantTable table = makeRequantTable(bias, multiplier, shift, 77, lo);
      for (int pixels : {1, 2, 5, 33}) {
        std::vector<int32_t> acc(static_cast<size_t>(pixels) * cout);
        for (size_t i = 0; i < acc.size(); ++i)
          acc[i] = (i % 3 == 0) ? anyValue(rng) : smallValue(rng);
        acc[0] = std::numeric_limits<int32_t>::max() / 2;
        std::vector<uint8_t> expected(acc.size()), got(acc.size(), 1);
        requantizeReference(acc.data(), acc.size(), table, expected.data());
        for (const Int8Kernel* kernel : availableKernels()) {
          std::fill(got.begin(), got.end(), 1);
          kernel->requantize(acc.data(), acc.size(), table, got.data());
          EXPECT_EQ(got, expected) << kernel->name << " cout " << cout << " pixels " << pixels;
        }
      }
    }
  }
}

// The corners of the rounding: saturation of the left shift and of the doubling high multiply
// (INT32_MIN), exact ties of the right shift on both signs, zero multipliers, every shift.
TEST(RnnetKernels, VectorRequantizationIsBitExactAtTheExtremes) {
  const int32_t lowest = std::numeric_limits<int32_t>::min();
  const int32_t highest = std::numeric_limits<int32_t>::max();
  std::vector<int32_t> values = {lowest, lowest + 1, -1, 0, 1, highest - 1, highest};
  for (int e = 1; e <= 31; ++e) {
    // Odd multiples of 2^(e-1) that fit in int32 (3 * 2^30 does not).
    const int64_t tie = int64_t{1} << (e - 1);
    for (int64_t v : {tie, -tie, 3 * tie, -3 * tie}) {
      if (v >= lowest && v <= highest) values.push_back(static_cast<int32_t>(v));
    }
  }
  std::vector<int32_t> bias(16, 0), multiplier, shift;
  for (int c = 0; c < 16; ++c) {
    // Shifts from -31 (tiny scales) to +30 (left shifts that saturate), and a zero multiplier.
    const int s = c == 15 ? 0 : -31 + c * 4;
    multiplier.push_back(c == 15 ? 0 : (c % 2 ? lowest + 1 : (1 << 30) + c * 12345));
    shift.push_back(std::min(s, 30));
  }
  multiplier[3] = highest;
  // Zero point 0: the rescaled value can be INT32_MAX here, and adding a zero point to it would
  // overflow in the reference itself (real accumulators stay far from that).
  for (int32_t lo : {0, 100}) {
    const RequantTable table = makeRequantTable(bias, multiplier, shift, 0, lo);
    // Every value in every lane.
    std::vector<int32_t> acc;
    for (int32_t v : values)
      for (int c = 0; c < 16; ++c) acc.push_back(v);
    std::vector<uint8_t> expected(acc.size()), got(acc.size());
    requantizeReference(acc.data(), acc.size(), table, expected.data());
    for (const Int8Kernel* kernel : availableKernels()) {
      kernel->requantize(acc.data(), acc.size(), table, got.data());
      EXPECT_EQ(got, expected) << kernel->name << " lo " << lo;
    }
  }
}

TEST(RnnetKernels, VectorAddIsBitExact) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> scale(0.001, 0.2);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 40; ++trial) {
    const fixed::AddParams p = fixed::makeAddParams(scale(rng), byte(rng), scale(rng), byte(rng),
                                                    scale(rng), byte(rng), trial % 2 == 0);
    const size_t count = 1 + static_cast<size_t>(trial) * 37;
    std::vector<uint8_t> a(count), b(count), expected(count), got(count);
    for (size_t i = 0; i < count; ++i) {
      a[i] = static_cast<uint8_t>(byte(rng));
      b[i] = static_cast<uint8_t>(byte(rng));
    }
    addReference(a.data(), b.data(), count, p, expected.data());
    for (const Int8Kernel* kernel : availableKernels()) {
      kernel->add(a.data(), b.data(), count, p, got.data());
      EXPECT_EQ(got, expected) << kernel->name << " trial " << trial;
    }
  }
}

Node randomConv(int k, int stride, int cin, int cout, bool relu, bool floatOutput,
                std::mt19937& rng) {
  Node n;
  n.op = OpType::Conv;
  n.k = k;
  n.stride = stride;
  n.pad = k / 2;
  n.cin = cin;
  n.cout = cout;
  n.relu = relu;
  n.quantized = true;
  n.floatOutput = floatOutput;
  n.qweight = randomWeights(static_cast<size_t>(cout) * k * k * cin, rng);
  std::uniform_int_distribution<int32_t> bias(-20000, 20000);
  std::uniform_real_distribution<float> scale(0.001f, 0.01f);
  for (int o = 0; o < cout; ++o) {
    n.qbias.push_back(bias(rng));
    n.weightScale.push_back(scale(rng));
  }
  n.outQ = {0.05f, 37};
  return n;
}

TEST(RnnetKernels, Int8ConvolutionsAreBitExactAcrossKernelsAndThreads) {
  std::mt19937 rng(3);
  struct Case {
    int k, stride, cin, cout, h, w;
    bool relu, floatOutput;
  };
  const Case cases[] = {{1, 1, 3, 5, 4, 8, false, false},
                        {3, 1, 5, 7, 6, 10, true, false},
                        {3, 2, 8, 16, 9, 12, true, false},
                        {7, 2, 4, 8, 16, 32, true, false},
                        {1, 2, 13, 17, 7, 14, false, false},
                        {3, 1, 16, 3, 8, 16, false, true},
                        {3, 1, 1, 1, 1, 2, false, false},
                        {7, 2, 3, 33, 5, 6, true, false},
                        {3, 2, 31, 19, 11, 22, true, false},
                        {5, 1, 9, 24, 3, 5, false, false},
                        // channel counts whose patch rows suit the in-place (no im2col) kernels
                        {3, 1, 8, 8, 13, 26, true, false},
                        {3, 1, 4, 3, 6, 12, false, true},
                        {1, 1, 16, 32, 5, 10, false, false},
                        {1, 2, 32, 64, 6, 12, false, false},
                        {3, 2, 12, 20, 9, 18, true, false},
                        {7, 2, 4, 32, 14, 28, true, false},
                        {3, 1, 64, 64, 4, 8, true, false},
                        {3, 1, 8, 8, 1, 2, true, false},
                        // wide rows: full AVX-512 tiles of pixels sharing registers (<= 4 and
                        // <= 8 channels, pixel strides 8-32 bytes)
                        {3, 1, 8, 3, 3, 100, false, true},
                        {3, 2, 4, 4, 5, 200, true, false},
                        {1, 1, 8, 2, 2, 60, false, false},
                        {3, 1, 8, 8, 3, 52, true, false},
                        {3, 2, 16, 5, 4, 110, false, false},
                        {1, 2, 16, 7, 3, 98, true, false}};
  const QuantParams inQ{0.02f, 121};
  for (const Case& c : cases) {
    const Node n = randomConv(c.k, c.stride, c.cin, c.cout, c.relu, c.floatOutput, rng);
    Tensor in = Tensor::makeQuantized(c.h, c.w, c.cin, inQ);
    in.u8 = randomBytes(in.elements(), rng);
    ThreadPool one(1), three(3);
    const Tensor reference = convInt8(in, n, planInt8Conv(n, inQ, scalarKernel()), one);
    for (const Int8Kernel* kernel : availableKernels()) {
      const Int8ConvPlan plan = planInt8Conv(n, inQ, *kernel);
      for (ThreadPool* pool : {&one, &three}) {
        const Tensor out = convInt8(in, n, plan, *pool);
        ASSERT_EQ(out.height, reference.height);
        ASSERT_EQ(out.width, reference.width);
        if (c.floatOutput)
          EXPECT_EQ(out.f, reference.f) << kernel->name << " k" << c.k << " s" << c.stride;
        else
          EXPECT_EQ(out.u8, reference.u8) << kernel->name << " k" << c.k << " s" << c.stride;
      }
    }
  }
}

TEST(RnnetKernels, Int8ConvolutionMatchesRealArithmetic) {
  // The scalar path against a double-precision evaluation of the same quantized convolution,
  // including the wrap-around in width and the zero-point padding in height.
  std::mt19937 rng(4);
  const Node n = randomConv(3, 2, 5, 6, false, false, rng);
  const QuantParams inQ{0.02f, 121};
  Tensor in = Tensor::makeQuantized(6, 8, 5, inQ);
  in.u8 = randomBytes(in.elements(), rng);
  ThreadPool pool(1);
  const Tensor out = convInt8(in, n, planInt8Conv(n, inQ, scalarKernel()), pool);
  for (int oy = 0; oy < out.height; ++oy)
    for (int ox = 0; ox < out.width; ++ox)
      for (int o = 0; o < n.cout; ++o) {
        double acc = n.qbias[o];
        for (int ky = 0; ky < 3; ++ky)
          for (int kx = 0; kx < 3; ++kx) {
            const int y = oy * 2 - 1 + ky;
            const int x = ((ox * 2 - 1 + kx) % in.width + in.width) % in.width;
            if (y < 0 || y >= in.height) continue;
            for (int c = 0; c < n.cin; ++c)
              acc += (in.u8[(static_cast<size_t>(y) * in.width + x) * n.cin + c] - inQ.zeroPoint) *
                     n.qweight[((static_cast<size_t>(o) * 3 + ky) * 3 + kx) * n.cin + c];
          }
        const double real = acc * inQ.scale * n.weightScale[o];
        const double expected =
            std::clamp(std::round(real / n.outQ.scale) + n.outQ.zeroPoint, 0.0, 255.0);
        ASSERT_NEAR(out.u8[(static_cast<size_t>(oy) * out.width + ox) * n.cout + o], expected, 1.0);
      }
}

}  // namespace
}  // namespace rig::rnnet
