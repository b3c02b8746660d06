// SPDX-License-Identifier: MIT
#pragma once
/// The instruction sets a vectorised plugin kernel is compiled for, one function each
/// (`__attribute__((target(...)))`), chosen at run time. Every variant must run the same IEEE
/// operations in the same order (-ffp-contract=off), so the choice never changes a result.

#include <utility>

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

/// Calls a kernel's variant for `isa`: three functions of one signature, each compiled for its
/// instruction set.
template <class Fn, class... Args>
void call_for_isa(KernelIsa isa, Fn avx512, Fn avx2, Fn baseline, Args&&... args) {
  switch (isa) {
    case KernelIsa::avx512:
      avx512(std::forward<Args>(args)...);
      return;
    case KernelIsa::avx2:
      avx2(std::forward<Args>(args)...);
      return;
    case KernelIsa::baseline:
      baseline(std::forward<Args>(args)...);
      return;
  }
}

}  // namespace pelletdem
