// Stand-alone bit-exactness check of the ARM64 int8 kernels (NEON, dot product) against the
// scalar reference, for cross-compiling and running under qemu-aarch64 (check_arm_kernels.sh);
// no gtest or OpenCV so it links statically with just the cross compiler.
#include <cstdio>
#include <random>
#include <vector>

#include "pipeline/rnnet/int8_kernel.h"

using namespace rig::rnnet;

static std::vector<int32_t> run(const Int8Kernel& k, const std::vector<int8_t>& w, int cout,
                                int depth, const std::vector<uint8_t>& a, int rows) {
  PackedWeights packed;
  k.pack(w.data(), cout, depth, packed);
  std::vector<uint8_t> padded(static_cast<size_t>(rows) * packed.paddedDepth, 0);
  for (int r = 0; r < rows; ++r)
    for (int d = 0; d < depth; ++d) padded[r * packed.paddedDepth + d] = a[r * depth + d];
  std::vector<int32_t> acc(static_cast<size_t>(rows) * cout, -1);
  k.gemm(padded.data(), rows, packed, acc.data());
  return acc;
}

int main() {
  std::mt19937 rng(11);
  const int shapes[][3] = {{1, 1, 1},   {2, 5, 7},     {7, 16, 9},   {13, 17, 36}, {12, 8, 196},
                           {6, 32, 72}, {25, 33, 147}, {31, 3, 288}, {9, 19, 4608}};
  int failures = 0, checks = 0;
  const auto kernels = availableKernels();
  for (const Int8Kernel* k : kernels) std::printf("kernel available: %s\n", k->name);
  for (const Int8Kernel* k : kernels)
    for (const auto& s : shapes) {
      std::vector<uint8_t> a(static_cast<size_t>(s[0]) * s[2]);
      std::vector<int8_t> w(static_cast<size_t>(s[1]) * s[2]);
      for (auto& v : a) v = static_cast<uint8_t>(rng());
      for (auto& v : w) v = static_cast<int8_t>(static_cast<int>(rng() % 255) - 127);
      if (s[2] == 4608) {  // extreme sums
        for (auto& v : a) v = 255;
        for (auto& v : w) v = 127;
      }
      ++checks;
      if (run(*k, w, s[1], s[2], a, s[0]) != run(scalarKernel(), w, s[1], s[2], a, s[0])) {
        std::printf("MISMATCH %s rows %d cout %d depth %d\n", k->name, s[0], s[1], s[2]);
        ++failures;
      }
    }
  std::printf("%d checks, %d failures\n", checks, failures);
  return failures == 0 && kernels.size() >= 2 ? 0 : 1;
}
