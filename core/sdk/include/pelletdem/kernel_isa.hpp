// SPDX-License-Identifier: MIT
#pragma once
/// The instruction sets a vectorised plugin kernel is compiled for, one function each
/// (`__attribute__((target(...)))`), chosen at run time. Every variant must run the same IEEE
/// operations in the same order (-ffp-contract=off), so the choice never changes a result.

#include <cstddef>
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

/// The three variants of a kernel body `Body(args, begin, end)` (an always-inline function, so
/// each variant is its own compilation of it for its instruction set), and the call of the one
/// for `isa`.
template <class Args, void (*Body)(const Args&, std::size_t, std::size_t)>
struct KernelVariants {
  __attribute__((target("avx512f"))) static void avx512(const Args& a, std::size_t begin,
                                                        std::size_t end) {
    Body(a, begin, end);
  }
  __attribute__((target("avx2"))) static void avx2(const Args& a, std::size_t begin,
                                                   std::size_t end) {
    Body(a, begin, end);
  }
  static void baseline(const Args& a, std::size_t begin, std::size_t end) { Body(a, begin, end); }
  static void run(KernelIsa isa, const Args& a, std::size_t begin, std::size_t end) {
    call_for_isa(isa, &avx512, &avx2, &baseline, a, begin, end);
  }
};

}  // namespace pelletdem
