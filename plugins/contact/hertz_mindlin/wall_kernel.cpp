// SPDX-License-Identifier: MIT
//
// Vectorised Hertz–Mindlin particle–wall law (Mindlin 1949; Tsuji, Tanaka & Ishida 1992;
// pelletdem docs/theory.md §2), the walls' twin of pair_kernel.cpp. Per contact:
//   R* = r_i,  m* = m_i,  R_i = r_i − δ_n/2,  v_c = (v_i + ω_i × R_i n) − v_wall,
//   the law of kernel_law.hpp,  τ_i = R_i n × F_t,  CDT magnitude μ_r max(F_n, 0) R_i.
// Built, like the pair kernel, without contraction and with sqrt free of errno, so every
// instruction-set variant rounds as the scalar law does.
#include "wall_kernel.hpp"

#include <pelletdem/kernel_v3.hpp>

#include "kernel_law.hpp"

namespace pelletdem::hertz_mindlin {
namespace {

using namespace pelletdem::kernel;

[[gnu::always_inline]] inline void wall_body(const WallKernelArgs& a, std::size_t begin,
                                             std::size_t end) {
  const Index* const __restrict particle = a.particle;
  const Index* const __restrict wall = a.wall;
  const double* const __restrict nrm = a.normal;
  const double* const __restrict ovl = a.overlap;
  const double* const __restrict wvel = a.wall_velocity;
  double* const __restrict spr = a.spring;
  const double* const __restrict vel = a.velocity;
  const double* const __restrict omg = a.angular_velocity;
  const double* const __restrict rad = a.radius;
  const double* const __restrict mas = a.mass;
  const Index* const __restrict mat = a.material;
  const Index* const __restrict wmat = a.wall_material;
  const double* const __restrict es = a.e_star;
  const double* const __restrict gs = a.g_star;
  const double* const __restrict bt = a.beta;
  const double* const __restrict ms = a.mu_s;
  const double* const __restrict mr = a.mu_r;
  double* const __restrict fo = a.force;
  double* const __restrict to = a.torque;
  double* const __restrict fn_out = a.normal_force;
  double* const __restrict cdt = a.cdt;
  const std::size_t n_mat = a.n_materials;
  const double dt = a.dt;
  const bool clip = a.clip_attractive_normal;
#pragma GCC ivdep
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = particle[k];
    const std::size_t c = static_cast<std::size_t>(mat[i]) * n_mat + wmat[wall[k]];
    const V3 n = load3(nrm, k);
    const double delta = ovl[k];
    const double r = rad[i];
    const double lever = r - 0.5 * delta;
    const V3 v_c = (load3(vel, i) + cross(load3(omg, i), n * lever)) - load3(wvel, k);
    const KernelLoads law = kernel_law(n, delta, r, mas[i], v_c, load3(spr, k),
                                       KernelConstants{es[c], gs[c], bt[c], ms[c]}, dt, clip);
    const V3 f_t = law.force + n * law.f_n;  // tangential part only
    store3(spr, k, law.spring);
    store3(fo, k, law.force);
    store3(to, k, cross(n * lever, f_t));
    fn_out[k] = law.f_n;
    cdt[k] = mr[c] * law.f_n_pos * lever;
  }
}

}  // namespace

void evaluate_wall_range(KernelIsa isa, const WallKernelArgs& a, std::size_t begin,
                         std::size_t end) {
  KernelVariants<WallKernelArgs, wall_body>::run(isa, a, begin, end);
}

}  // namespace pelletdem::hertz_mindlin
