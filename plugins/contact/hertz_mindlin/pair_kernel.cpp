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
// The same IEEE operations in the same order as the scalar law of contact_law.hpp; its branches
// become selects, so the loop has none and the compiler vectorises it. Each instruction-set
// variant (AVX-512, AVX2, baseline SSE2; chosen at run time) is built without contraction
// (-ffp-contract=off) and with sqrt free of errno (-fno-math-errno), so all agree bit for bit.
#include "pair_kernel.hpp"

#include <cmath>
#include <pelletdem/kernel_v3.hpp>

namespace pelletdem::hertz_mindlin {
namespace {

using namespace pelletdem::kernel;

/// std::max(x, 0.0) as a select: (x < 0) ? 0 : x.
[[gnu::always_inline]] inline double positive_part(double x) {
  return select_bits(x < 0.0, 0.0, x);
}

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
  const double sqrt56 = std::sqrt(5.0 / 6.0);
  const double normal_damping = -2.0 * sqrt56;  // c_n = this β sqrt(S_n m*)
  const double tangent_damping = 2.0 * sqrt56;  // −c_t = this β sqrt(S_t m*)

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

    // Normal.
    const double sqrt_rd = std::sqrt(r_eff * delta);
    const double s_n = 2.0 * es[c] * sqrt_rd;
    const double v_n = dot(v_c, n);
    const double c_n = normal_damping * bt[c] * std::sqrt(s_n * m_eff);
    const double f_n_raw = (2.0 / 3.0) * s_n * delta + c_n * v_n;
    const double f_n = select_bits(clip & (f_n_raw < 0.0), 0.0, f_n_raw);
    const double f_n_pos = positive_part(f_n);

    // Tangential: the spring turned into the tangent plane at its length, then advanced.
    const V3 v_t = v_c - n * v_n;
    const V3 old = load3(spr, k);
    const double len2 = dot(old, old);
    const V3 in_plane = old - n * dot(old, n);
    const double s2 = dot(in_plane, in_plane);
    const V3 turned = select3(
        len2 == 0.0, old, select3(s2 == 0.0, V3{0.0, 0.0, 0.0}, in_plane * std::sqrt(len2 / s2)));
    const V3 spring = turned + v_t * dt;
    const double s_t = 8.0 * gs[c] * sqrt_rd;
    const V3 f_s = spring * (-s_t);
    const V3 f_d = v_t * (tangent_damping * bt[c] * std::sqrt(s_t * m_eff));
    const double cap = ms[c] * f_n_pos;
    const double f_s_norm = std::sqrt(dot(f_s, f_s));
    // Also sliding (no tangential load) without friction or normal load; bitwise, not
    // short-circuit.
    const bool slide = (f_s_norm > cap) | (cap == 0.0);
    const V3 slid = spring * select_bits(f_s_norm > 0.0, cap / f_s_norm, 0.0);
    const V3 spring_out = select3(slide, slid, spring);
    const V3 f_s_out = select3(slide, slid * (-s_t), f_s);
    const V3 f_d_out = select3(slide, V3{0.0, 0.0, 0.0}, f_d);

    const V3 force = n * (-f_n) + f_s_out + f_d_out;
    const V3 f_t = force + n * f_n;  // tangential part only
    store3(spr, k, spring_out);
    store3(fo, k, force);
    store3(to_i, k, cross(n * lever_i, f_t));
    store3(to_j, k, cross(n * lever_j, f_t));  // (x_c − x_j) × (−F_t), x_c − x_j = −R_j n
    fn_out[k] = f_n;
    cdt_i[k] = mr[c] * f_n_pos * lever_i;
    cdt_j[k] = mr[c] * f_n_pos * lever_j;
  }
}

[[gnu::always_inline]] inline void evaluate_body(const PairKernelArgs& a, std::size_t begin,
                                                 std::size_t end) {
  evaluate_law<false>(a, begin, end);
}
[[gnu::always_inline]] inline void evaluate_uniform_body(const PairKernelArgs& a, std::size_t begin,
                                                         std::size_t end) {
  evaluate_law<true>(a, begin, end);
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
    KernelVariants<PairKernelArgs, evaluate_uniform_body>::run(isa, a, begin, end);
  else
    KernelVariants<PairKernelArgs, evaluate_body>::run(isa, a, begin, end);
}

void add_cdt_range(KernelIsa isa, const CdtKernelArgs& a, std::size_t begin, std::size_t end) {
  KernelVariants<CdtKernelArgs, add_cdt_body>::run(isa, a, begin, end);
}

}  // namespace pelletdem::hertz_mindlin
