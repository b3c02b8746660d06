// SPDX-License-Identifier: MIT
//
// Vectorised Hertz–Mindlin sphere–sphere law (Mindlin 1949; Tsuji, Tanaka & Ishida 1992; the
// EDEM "Hertz-Mindlin (no slip)" documentation; pelletdem docs/theory.md §2). Per contact:
//   1/R* = 1/r_i + 1/r_j,  1/m* = 1/m_i + 1/m_j,  R_i = r_i − δ_n/2,
//   v_c = (v_i + ω_i × R_i n) − (v_j + ω_j × (−R_j n)),
//   S_n = 2E* sqrt(R* δ_n),  F_n = (2/3) S_n δ_n − 2 sqrt(5/6) β sqrt(S_n m*) v_c·n,
//   δ_t ← reproject(δ_t, n) + v_t Δt,  S_t = 8G* sqrt(R* δ_n),
//   F_s = −S_t δ_t,  F_d = 2 sqrt(5/6) β sqrt(S_t m*) v_t,  |F_s| > μ_s max(F_n, 0): slide,
//   F_i = −F_n n + F_s + F_d,  τ_i = R_i n × F_t,  τ_j = R_j n × F_t,
//   CDT magnitudes μ_r max(F_n, 0) R_i and μ_r max(F_n, 0) R_j.
// The law itself is kernel_law.hpp's, which the wall kernel shares: the same IEEE operations in
// the same order as the scalar law of contact_law.hpp, with selects for its branches, so the
// loop has none and the compiler vectorises it. Each instruction-set
// variant (AVX-512, AVX2, baseline SSE2; chosen at run time) is built without contraction
// (-ffp-contract=off) and with sqrt free of errno (-fno-math-errno), so all agree bit for bit.
#include "pair_kernel.hpp"

#include <cmath>
#include <pelletdem/kernel_v3.hpp>

#include "kernel_law.hpp"

namespace pelletdem::hertz_mindlin {
namespace {

using namespace pelletdem::kernel;

/// The whole law; inlined into one function per instruction set and material mode below.
template <bool Uniform>
[[gnu::always_inline]] inline void evaluate_law(const PairKernelArgs& a, std::size_t begin,
                                                std::size_t end) {
  const Index* const __restrict first = a.first;
  const Index* const __restrict second = a.second;
  const double* const __restrict nrm = a.normal;
  const double* const __restrict ovl = a.overlap;
  double* const __restrict spr = a.spring;
  const double* const __restrict vel = a.velocity;
  const double* const __restrict omg = a.angular_velocity;
  const double* const __restrict rad = a.radius;
  const double* const __restrict mas = a.mass;
  const Index* const __restrict mat = a.material;
  // Uniform: the columns start at the one material pair, and every contact reads entry 0.
  const std::size_t column_start = Uniform ? a.uniform_pair : 0;
  const double* const __restrict es = a.e_star + column_start;
  const double* const __restrict gs = a.g_star + column_start;
  const double* const __restrict bt = a.beta + column_start;
  const double* const __restrict ms = a.mu_s + column_start;
  const double* const __restrict mr = a.mu_r + column_start;
  double* const __restrict fo = a.force_on_first;
  double* const __restrict to_i = a.torque_on_first;
  double* const __restrict to_j = a.torque_on_second;
  double* const __restrict fn_out = a.normal_force;
  double* const __restrict cdt_i = a.cdt_first;
  double* const __restrict cdt_j = a.cdt_second;
  const std::size_t n_mat = a.n_materials;
  const double dt = a.dt;
  const bool clip = a.clip_attractive_normal;

#pragma GCC ivdep
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = first[k], j = second[k];
    const std::size_t c = Uniform ? 0 : static_cast<std::size_t>(mat[i]) * n_mat + mat[j];
    const V3 n = load3(nrm, k);
    const double delta = ovl[k];
    const double r_i = rad[i], r_j = rad[j];
    const double m_i = mas[i], m_j = mas[j];
    const double lever_i = r_i - 0.5 * delta;
    const double lever_j = r_j - 0.5 * delta;
    const V3 v_c = (load3(vel, i) + cross(load3(omg, i), n * lever_i)) -
                   (load3(vel, j) + cross(load3(omg, j), n * (-lever_j)));
    const double r_eff = r_i * r_j / (r_i + r_j);
    const double m_eff = m_i * m_j / (m_i + m_j);

    const KernelLoads law = kernel_law(n, delta, r_eff, m_eff, v_c, load3(spr, k),
                                       KernelConstants{es[c], gs[c], bt[c], ms[c]}, dt, clip);
    const V3 force = law.force;
    const double f_n = law.f_n, f_n_pos = law.f_n_pos;
    const V3 f_t = force + n * f_n;  // tangential part only
    store3(spr, k, law.spring);
    store3(fo, k, force);
    store3(to_i, k, cross(n * lever_i, f_t));
    store3(to_j, k, cross(n * lever_j, f_t));  // (x_c − x_j) × (−F_t), x_c − x_j = −R_j n
    fn_out[k] = f_n;
    cdt_i[k] = mr[c] * f_n_pos * lever_i;
    cdt_j[k] = mr[c] * f_n_pos * lever_j;
  }
}

/// One side's CDT torque, −(m s/|ω|) ω, or zero while |ω| < 1e-12 or m = 0; added to t.
[[gnu::always_inline]] inline V3 add_cdt_side(V3 t, V3 w, double spin, double magnitude,
                                              double scale) {
  const V3 torque = w * (-magnitude * scale / spin);
  const bool none = (spin < 1e-12) | (magnitude == 0.0);
  return t + select3(none, V3{0.0, 0.0, 0.0}, torque);
}

[[gnu::always_inline]] inline void add_cdt_body(const CdtKernelArgs& a, std::size_t begin,
                                                std::size_t end) {
  const Index* const __restrict first = a.first;
  const Index* const __restrict second = a.second;
  const double* const __restrict omg = a.angular_velocity;
  const double* const __restrict spin = a.spin;
  const double* const __restrict scale = a.scale;
  const double* const __restrict m_i = a.cdt_first;
  const double* const __restrict m_j = a.cdt_second;
  double* const __restrict t_i = a.torque_on_first;
  double* const __restrict t_j = a.torque_on_second;
#pragma GCC ivdep
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = first[k], j = second[k];
    store3(t_i, k, add_cdt_side(load3(t_i, k), load3(omg, i), spin[i], m_i[k], scale[i]));
    store3(t_j, k, add_cdt_side(load3(t_j, k), load3(omg, j), spin[j], m_j[k], scale[j]));
  }
}

}  // namespace

void evaluate_pair_range(KernelIsa isa, const PairKernelArgs& a, std::size_t begin,
                         std::size_t end) {
  if (a.uniform)
    KernelVariants<PairKernelArgs, evaluate_law<true>>::run(isa, a, begin, end);
  else
    KernelVariants<PairKernelArgs, evaluate_law<false>>::run(isa, a, begin, end);
}

void add_cdt_range(KernelIsa isa, const CdtKernelArgs& a, std::size_t begin, std::size_t end) {
  KernelVariants<CdtKernelArgs, add_cdt_body>::run(isa, a, begin, end);
}

}  // namespace pelletdem::hertz_mindlin
