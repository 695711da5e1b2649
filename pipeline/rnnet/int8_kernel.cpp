// Run-time choice of the int8 kernel: CPU feature checks on x86-64 and ARM64.
#include "pipeline/rnnet/int8_kernel.h"

#include "pipeline/core/error.h"

#if defined(__aarch64__)
#include <sys/auxv.h>
#ifndef HWCAP_ASIMDDP
#define HWCAP_ASIMDDP (1 << 20)
#endif
#endif

namespace rig::rnnet {

#if !defined(RIG_RNNET_HAVE_X86_KERNELS)
const Int8Kernel* avx2Kernel() {
  return nullptr;
}
const Int8Kernel* avx512VnniKernel() {
  return nullptr;
}
#endif
#if !defined(__aarch64__)
const Int8Kernel* neonKernel() {
  return nullptr;
}
const Int8Kernel* neonDotKernel() {
  return nullptr;
}
#endif

namespace {

bool cpuHas(KernelChoice choice) {
  switch (choice) {
    case KernelChoice::Auto:
    case KernelChoice::Scalar:
      return true;
#if defined(RIG_RNNET_HAVE_X86_KERNELS)
    case KernelChoice::Avx2:
      return __builtin_cpu_supports("avx2");
    case KernelChoice::Avx512Vnni:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512vnni");
#endif
#if defined(__aarch64__)
    case KernelChoice::Neon:
      return true;
    case KernelChoice::NeonDot:
      return (getauxval(AT_HWCAP) & HWCAP_ASIMDDP) != 0;
#endif
    default:
      return false;
  }
}

}  // namespace

KernelChoice parseKernelChoice(const std::string& name) {
  if (name == "auto") return KernelChoice::Auto;
  if (name == "scalar") return KernelChoice::Scalar;
  if (name == "avx2") return KernelChoice::Avx2;
  if (name == "avx512vnni") return KernelChoice::Avx512Vnni;
  if (name == "neon") return KernelChoice::Neon;
  if (name == "neondot") return KernelChoice::NeonDot;
  throw Error("unknown int8 kernel '" + name +
              "' (expected auto, scalar, avx2, avx512vnni, neon or neondot)");
}

const Int8Kernel* findKernel(KernelChoice choice) {
  if (!cpuHas(choice)) return nullptr;
  switch (choice) {
    case KernelChoice::Scalar:
      return &scalarKernel();
    case KernelChoice::Avx2:
      return avx2Kernel();
    case KernelChoice::Avx512Vnni:
      return avx512VnniKernel();
    case KernelChoice::Neon:
      return neonKernel();
    case KernelChoice::NeonDot:
      return neonDotKernel();
    case KernelChoice::Auto:
      break;
  }
  for (KernelChoice best :
       {KernelChoice::Avx512Vnni, KernelChoice::NeonDot, KernelChoice::Avx2, KernelChoice::Neon})
    if (const Int8Kernel* k = findKernel(best)) return k;
  return &scalarKernel();
}

const Int8Kernel& selectKernel(KernelChoice choice) {
  const Int8Kernel* k = findKernel(choice);
  if (!k) throw Error("the requested int8 kernel is not available on this CPU or build");
  return *k;
}

std::vector<const Int8Kernel*> availableKernels() {
  std::vector<const Int8Kernel*> kernels = {&scalarKernel()};
  for (KernelChoice c :
       {KernelChoice::Avx2, KernelChoice::Avx512Vnni, KernelChoice::Neon, KernelChoice::NeonDot})
    if (const Int8Kernel* k = findKernel(c)) kernels.push_back(k);
  return kernels;
}

}  // namespace rig::rnnet
