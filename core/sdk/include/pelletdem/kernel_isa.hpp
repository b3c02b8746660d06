// SPDX-License-Identifier: MIT
#pragma once
/// The instruction sets a vectorised plugin kernel is compiled for, one function each
/// (`__attribute__((target(...)))`), chosen at run time. Every variant must run the same IEEE
/// operations in the same order (-ffp-contract=off), so the choice never changes a result.

namespace pelletdem {

enum class KernelIsa { baseline, avx2, avx512 };

inline bool kernel_isa_supported(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::avx512:
      return __builtin_cpu_supports("avx512f");
    case KernelIsa::avx2:
      return __builtin_cpu_supports("avx2");
    case KernelIsa::baseline:
      return true;
  }
  return false;
}

/// The widest instruction set this CPU runs.
inline KernelIsa best_kernel_isa() {
  if (kernel_isa_supported(KernelIsa::avx512)) return KernelIsa::avx512;
  if (kernel_isa_supported(KernelIsa::avx2)) return KernelIsa::avx2;
  return KernelIsa::baseline;
}

}  // namespace pelletdem
