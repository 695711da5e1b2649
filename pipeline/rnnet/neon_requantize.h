// NEON requantization of int32 accumulators to uint8 (ARM64), shared by the NEON kernels:
// bit-exact with requantizeReference. Why by hand: the fixed_point.h rounding maps one to one
// onto SQRDMULH (saturatingRoundingDoublingHighMul), SQSHL (the saturating left shift) and
// SRSHL after a sign fix-up (roundingDivideByPOT), as gemmlowp's NEON path does, and the scalar
// loop was the largest part of the RN-Net stage after the GEMM in the Cortex-A76 estimate.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pipeline/rnnet/int8_kernel.h"

namespace rig::rnnet {

void requantizeNeon(const int32_t* acc, size_t count, const RequantTable& table, uint8_t* out);

}  // namespace rig::rnnet
