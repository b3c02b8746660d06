// SPDX-License-Identifier: MIT
//
// The contact step limit of step_limit_kernel.hpp over a range of sphere–sphere contacts
// (docs/theory.md §1.3), vectorised: the branches of contact_step_limit become selects and every
// instruction-set variant runs its IEEE operations in its order (built, like the pair kernel,
// with -ffp-contract=off and -fno-math-errno), so the limits equal the scalar ones bit for bit.
#include "step_limit_kernel.hpp"

#include <pelletdem/select_bits.hpp>

namespace pelletdem::hertz_mindlin {
namespace {

template <bool Shares>
[[gnu::always_inline]] inline void step_limit_body(const StepLimitKernelArgs& a, std::size_t begin,
                                                   std::size_t end) {
  const Index* const __restrict first = a.first;
  const Index* const __restrict second = a.second;
  const double* const __restrict ovl = a.overlap;
  const double* const __restrict rad = a.radius;
  const double* const __restrict mas = a.mass;
  const double* const __restrict ine = a.inertia;
  const double* const __restrict sh = a.shares;
  const Index* const __restrict mat = a.material;
  const double* const __restrict es = a.e_star;
  const double* const __restrict gs = a.g_star;
  const double* const __restrict bt = a.beta;
  const double* const __restrict ms = a.mu_s;
  double* const __restrict out = a.limit;
  const std::size_t n_mat = a.n_materials;
  const double sqrt56 = std::sqrt(5.0 / 6.0);  // kSqrt56
  const double infinity = std::numeric_limits<double>::infinity();
#pragma GCC ivdep
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = first[k], j = second[k];
    const std::size_t c = static_cast<std::size_t>(mat[i]) * n_mat + mat[j];
    const double delta = ovl[k];
    const double r_i = rad[i], r_j = rad[j];
    const double l_i = r_i - 0.5 * delta, l_j = r_j - 0.5 * delta;
    const double r_eff = r_i * r_j / (r_i + r_j);
    const double n_i = Shares ? sh[i] : 1.0, n_j = Shares ? sh[j] : 1.0;
    const double inv_m = n_i / mas[i] + n_j / mas[j];
    const double inv_m_t = inv_m + n_i * l_i * l_i / ine[i] + n_j * l_j * l_j / ine[j];
    const double sqrt_rd = std::sqrt(r_eff * delta);
    const double xi_n = -sqrt56 * bt[c];
    const double s_n = 2.0 * es[c] * sqrt_rd;
    const double s_t = 8.0 * gs[c] * sqrt_rd;
    const double normal = damped_step_limit(std::sqrt(s_n * inv_m), xi_n);
    const double tangential =
        damped_step_limit(std::sqrt(s_t * inv_m_t), xi_n * std::sqrt(inv_m_t / inv_m));
    const double both = select_bits(tangential < normal, tangential, normal);  // std::min
    out[k] = select_bits(!(sqrt_rd > 0.0), infinity, select_bits(ms[c] == 0.0, normal, both));
  }
}

}  // namespace

void step_limit_range(KernelIsa isa, const StepLimitKernelArgs& a, std::size_t begin,
                      std::size_t end) {
  if (a.shares)
    KernelVariants<StepLimitKernelArgs, step_limit_body<true>>::run(isa, a, begin, end);
  else
    KernelVariants<StepLimitKernelArgs, step_limit_body<false>>::run(isa, a, begin, end);
}

}  // namespace pelletdem::hertz_mindlin
