// SPDX-License-Identifier: MIT
#pragma once
/// The explicit-integration step limit of each sphere–sphere contact (docs/theory.md §1.3),
/// scalar for one contact and vectorised over a range of the batch. The limit is the smaller of
/// the damped normal mode (stiffness S_n, mass m*) and the tangential mode, whose mass
/// 1/m_t = 1/m_i + 1/m_j + l_i²/I_i + l_j²/I_j includes the rotations the tangential force
/// drives; both dashpots are sized with m*, so the tangential mode is the more strongly damped:
///   Δt = (2/ω)(sqrt(1 + ξ²) − ξ),  ω_n = sqrt(S_n/m*), ξ_n = −sqrt(5/6) β,
///   ω_t = sqrt(S_t/m_t), ξ_t = ξ_n sqrt(m*/m_t);  no tangential mode without friction.
/// With mass shares n_i (the element-eigenvalue partition of a particle's mass among its
/// contacts) each particle enters with m_i/n_i and I_i/n_i.
#include <cmath>
#include <cstddef>
#include <limits>
#include <pelletdem/bond_stability.hpp>
#include <pelletdem/kernel_isa.hpp>
#include <pelletdem/types.hpp>

#include "contact_law.hpp"

namespace pelletdem::hertz_mindlin {

/// Step limit of one contact, s, from R* δ_n, 1/m* and 1/m_t; infinity while R* δ_n ≤ 0.
inline double contact_step_limit(const PairConstants& c, double r_delta, double inv_m,
                                 double inv_m_t) {
  const double sqrt_rd = std::sqrt(r_delta);
  if (!(sqrt_rd > 0.0)) return std::numeric_limits<double>::infinity();
  const double xi_n = -kSqrt56 * c.beta;
  const double s_n = 2.0 * c.e_star * sqrt_rd;
  const double s_t = 8.0 * c.g_star * sqrt_rd;
  const double normal = damped_step_limit(std::sqrt(s_n * inv_m), xi_n);
  if (c.mu_s == 0.0) return normal;  // frictionless: no tangential spring
  const double tangential =
      damped_step_limit(std::sqrt(s_t * inv_m_t), xi_n * std::sqrt(inv_m_t / inv_m));
  return std::min(normal, tangential);
}

/// Everything one call reads and writes.
struct StepLimitKernelArgs {
  const Index* first;
  const Index* second;
  const double* overlap;    ///< δ_n, m
  const double* radius;     ///< m
  const double* mass;       ///< kg
  const double* inertia;    ///< kg·m²
  const double* shares;     ///< mass share n_i per particle, or null (all 1)
  const Index* material;    ///< per particle
  std::size_t n_materials;  ///< the constant columns are n_materials² long, row = first's
  const double* e_star;     ///< E*, Pa
  const double* g_star;     ///< G*, Pa
  const double* beta;       ///< restitution β ≤ 0
  const double* mu_s;       ///< sliding friction
  double* limit;            ///< out: each contact's step limit, s
};

/// Writes the limits of the contacts in [begin, end): contact_step_limit of each, bit for bit,
/// on every instruction set (tests/plugins/hertz_mindlin/test_step_limit_kernel.cpp).
void step_limit_range(KernelIsa isa, const StepLimitKernelArgs& a, std::size_t begin,
                      std::size_t end);

}  // namespace pelletdem::hertz_mindlin
