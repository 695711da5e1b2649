// The int8 matrix kernels behind the convolutions: one portable reference, SIMD variants
// chosen at run time, all computing the same exact int32 sums (tested bit-exact).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/rnnet/fixed_point.h"

namespace rig::rnnet {

// Weights of one convolution, rearranged by a kernel's pack(): the logical matrix is
// w[o][k], o < cout, k < depth (the OHWI weights flattened), int8.
struct PackedWeights {
  int cout = 0;
  int depth = 0;        // k * k * cin
  int paddedDepth = 0;  // depth rounded up to the kernel's depthAlign (rows of A use it)
  std::vector<int8_t> bytes;
  std::vector<int16_t> wide;    // kernels that multiply in 16 bits
  std::vector<int32_t> rowSum;  // sum over k of w[o][k]
  int lanesPerPixel = 0;        // kernel-specific layout tag (AVX-512: pixels share a vector)
};

// acc[r][o] = sum_k a[r][k] * w[o][k] for r < rows, with a uint8 (rows of paddedDepth bytes,
// zero past depth) and acc rows of cout int32. No zero points: the caller folds them into
// the bias (zero-point correction) and requantizes with fixed_point.h.
// Requantization constants of one convolution, tiled so that element i of a [pixel][cout]
// accumulator row uses entry i % period (period = lcm(cout, 16), a whole number of vectors).
struct RequantTable {
  int cout = 0;
  int period = 0;
  std::vector<int32_t> bias, multiplier, shift;
  int32_t zeroPoint = 0, lo = 0;  // lo: clamp floor (the zero point for a fused ReLU)
};
RequantTable makeRequantTable(const std::vector<int32_t>& bias,
                              const std::vector<int32_t>& multiplier,
                              const std::vector<int32_t>& shift, int32_t zeroPoint, int32_t lo);

// out[i] = fixed::requantize(acc[i] + bias, multiplier, zeroPoint, lo) for count elements
// starting at a pixel boundary: the reference every vector version must equal.
void requantizeReference(const int32_t* acc, size_t count, const RequantTable& table, uint8_t* out);

// out[i] = fixed::quantizedAdd(a[i], b[i], p): the reference for the vector versions.
void addReference(const uint8_t* a, const uint8_t* b, size_t count, const fixed::AddParams& p,
                  uint8_t* out);

struct Int8Kernel {
  const char* name;
  int depthAlign;
  void (*pack)(const int8_t* w, int cout, int depth, PackedWeights& out);
  void (*gemm)(const uint8_t* a, int rows, const PackedWeights& w, int32_t* acc);
  // Optional (nullptr: the caller gathers patches into rows for gemm). The same sums, reading
  // the patch of pixel p in place: kRows runs of `run` bytes at base + p * pixelStride +
  // r * rowStride, in the order of the flattened patch. Used only when run % depthAlign == 0.
  void (*gemmPatches)(const uint8_t* base, int pixels, size_t pixelStride, size_t rowStride,
                      int kRows, int run, const PackedWeights& w, int32_t* acc);
  // Requantization of accumulator rows, bit-exact with requantizeReference.
  void (*requantize)(const int32_t* acc, size_t count, const RequantTable& table, uint8_t* out);
  // Element-wise quantized add, bit-exact with addReference.
  void (*add)(const uint8_t* a, const uint8_t* b, size_t count, const fixed::AddParams& p,
              uint8_t* out);
};

enum class KernelChoice { Auto, Scalar, Avx2, Avx512Vnni, Neon, NeonDot };

KernelChoice parseKernelChoice(const std::string& name);  // "auto", "scalar", "avx2", ...

// nullptr when the kernel is not compiled in or this CPU lacks the instructions.
const Int8Kernel* findKernel(KernelChoice choice);

// The fastest available kernel (Auto), or the one asked for; throws rig::Error if unavailable.
const Int8Kernel& selectKernel(KernelChoice choice);

// Every kernel usable on this machine, reference first.
std::vector<const Int8Kernel*> availableKernels();

// Per-ISA entry points (defined in kernel_<isa>.cpp; absent ones are nullptr via findKernel).
const Int8Kernel& scalarKernel();
const Int8Kernel* avx2Kernel();
const Int8Kernel* avx512VnniKernel();
const Int8Kernel* neonKernel();
const Int8Kernel* neonDotKernel();

}  // namespace rig::rnnet
