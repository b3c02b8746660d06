// SPDX-License-Identifier: MIT
#pragma once
/// The Hertz–Mindlin normal and tangential law of one contact in the vectorised kernels' form
/// (equations at the top of hertz_mindlin.cpp; docs/theory.md §2): the same IEEE operations in
/// the same order as the scalar normal_and_tangential of contact_law.hpp, its branches written
/// as selects, so a loop over contacts that inlines it has no branch and vectorises. The sphere
/// pairs (pair_kernel.cpp) and the walls (wall_kernel.cpp) differ only in their kinematics.
#include <cmath>
#include <pelletdem/kernel_v3.hpp>

namespace pelletdem::hertz_mindlin {

/// What the law gives one contact.
struct KernelLoads {
  kernel::V3 force;   ///< on the first body, N
  kernel::V3 spring;  ///< the updated tangential spring δ_t, m
  double f_n;         ///< normal force, N (repulsive positive)
  double f_n_pos;     ///< max(F_n, 0), N
};

/// The constants of a contact's material pair.
struct KernelConstants {
  double e_star, g_star, beta, mu_s;
};

/// std::max(x, 0.0) as a select: (x < 0) ? 0 : x.
[[gnu::always_inline]] inline double positive_part(double x) {
  return select_bits(x < 0.0, 0.0, x);
}

/// The law for unit normal n (first → second), overlap δ_n, R*, m*, the contact-point velocity
/// v_c of the first body relative to the second and the spring `old` from the last step.
[[gnu::always_inline]] inline KernelLoads kernel_law(kernel::V3 n, double delta, double r_eff,
                                                     double m_eff, kernel::V3 v_c, kernel::V3 old,
                                                     KernelConstants k, double dt, bool clip) {
  using namespace pelletdem::kernel;
  const double sqrt56 = std::sqrt(5.0 / 6.0);
  const double normal_damping = -2.0 * sqrt56;  // c_n = this β sqrt(S_n m*)
  const double tangent_damping = 2.0 * sqrt56;  // −c_t = this β sqrt(S_t m*)

  // Normal.
  const double sqrt_rd = std::sqrt(r_eff * delta);
  const double s_n = 2.0 * k.e_star * sqrt_rd;
  const double v_n = dot(v_c, n);
  const double c_n = normal_damping * k.beta * std::sqrt(s_n * m_eff);
  const double f_n_raw = (2.0 / 3.0) * s_n * delta + c_n * v_n;
  const double f_n = select_bits(clip & (f_n_raw < 0.0), 0.0, f_n_raw);
  const double f_n_pos = positive_part(f_n);

  // Tangential: the spring turned into the tangent plane at its length, then advanced.
  const V3 v_t = v_c - n * v_n;
  const double len2 = dot(old, old);
  const V3 in_plane = old - n * dot(old, n);
  const double s2 = dot(in_plane, in_plane);
  const V3 turned = select3(len2 == 0.0, old,
                            select3(s2 == 0.0, V3{0.0, 0.0, 0.0}, in_plane * std::sqrt(len2 / s2)));
  const V3 spring = turned + v_t * dt;
  const double s_t = 8.0 * k.g_star * sqrt_rd;
  const V3 f_s = spring * (-s_t);
  const V3 f_d = v_t * (tangent_damping * k.beta * std::sqrt(s_t * m_eff));
  const double cap = k.mu_s * f_n_pos;
  const double f_s_norm = std::sqrt(dot(f_s, f_s));
  // Also sliding (no tangential load) without friction or normal load; bitwise, not
  // short-circuit.
  const bool slide = (f_s_norm > cap) | (cap == 0.0);
  const V3 slid = spring * select_bits(f_s_norm > 0.0, cap / f_s_norm, 0.0);
  const V3 spring_out = select3(slide, slid, spring);
  const V3 f_s_out = select3(slide, slid * (-s_t), f_s);
  const V3 f_d_out = select3(slide, V3{0.0, 0.0, 0.0}, f_d);
  return KernelLoads{n * (-f_n) + f_s_out + f_d_out, spring_out, f_n, f_n_pos};
}

}  // namespace pelletdem::hertz_mindlin
