// SPDX-License-Identifier: MIT
#pragma once
/// The per-step Hertz–Mindlin law of the particle–wall contacts over a contiguous range of the
/// wall batch, vectorised like the pair kernel (the same law, kernel_law.hpp; equations at the
/// top of hertz_mindlin.cpp): R* = r_i, m* = m_i, the wall's material in E* and G*, and the
/// wall's surface velocity subtracted from the contact-point velocity. Rolling resistance is
/// left to the caller: the kernel writes the normal force and the CDT magnitude it needs.
#include <cstddef>
#include <pelletdem/kernel_isa.hpp>
#include <pelletdem/types.hpp>

namespace pelletdem::hertz_mindlin {

/// Everything one call reads and writes. Vector arrays are xyz-interleaved, 3 doubles per entry.
struct WallKernelArgs {
  const Index* particle;
  const Index* wall;
  const double* normal;            ///< unit, particle → wall (3 per contact)
  const double* overlap;           ///< δ_n, m
  const double* wall_velocity;     ///< m/s at the contact point (3 per contact)
  double* spring;                  ///< tangential spring δ_t, m (3 per contact; read and updated)
  const double* velocity;          ///< m/s (3 per particle)
  const double* angular_velocity;  ///< rad/s (3 per particle)
  const double* radius;            ///< m
  const double* mass;              ///< kg
  const Index* material;           ///< per particle
  const Index* wall_material;      ///< per wall
  std::size_t n_materials;  ///< the constant columns are n_materials² long, row = particle's
  const double* e_star;     ///< E*, Pa
  const double* g_star;     ///< G*, Pa
  const double* beta;       ///< restitution β ≤ 0
  const double* mu_s;       ///< sliding friction
  const double* mu_r;       ///< rolling friction
  double dt;                ///< s, advances the springs
  bool clip_attractive_normal;
  double* force;         ///< on the particle, N (3 per contact)
  double* torque;        ///< on the particle, N·m, without rolling resistance (3 per contact)
  double* normal_force;  ///< F_n, N (repulsive positive)
  double* cdt;           ///< μ_r max(F_n, 0) R_i, N·m
};

/// Evaluates the wall contacts in [begin, end). Bit-identical to the scalar law of
/// contact_law.hpp on every instruction set and for any split into ranges
/// (tests/plugins/hertz_mindlin/test_wall_kernel.cpp).
void evaluate_wall_range(KernelIsa isa, const WallKernelArgs& a, std::size_t begin,
                         std::size_t end);

}  // namespace pelletdem::hertz_mindlin
