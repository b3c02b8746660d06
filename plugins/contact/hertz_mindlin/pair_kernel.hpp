// SPDX-License-Identifier: MIT
#pragma once
/// The per-step Hertz–Mindlin law of the sphere–sphere contacts over a contiguous range, written
/// so the compiler vectorises the contact loop (the same law as contact_law.hpp, equations at the
/// top of hertz_mindlin.cpp). Rolling resistance is left to the caller: the kernel writes the
/// normal force and the two CDT magnitudes it needs.
#include <cstddef>
#include <pelletdem/kernel_isa.hpp>
#include <pelletdem/types.hpp>

namespace pelletdem::hertz_mindlin {

/// Everything one kernel call reads and writes. Vector arrays are xyz-interleaved (the
/// batch's and the ParticleStore's Vec3 vectors), 3 doubles per entry.
struct PairKernelArgs {
  const Index* first;
  const Index* second;
  const double* normal;            ///< unit, first → second (3 per contact)
  const double* overlap;           ///< δ_n, m
  double* spring;                  ///< tangential spring δ_t, m (3 per contact; read and updated)
  const double* velocity;          ///< m/s (3 per particle)
  const double* angular_velocity;  ///< rad/s (3 per particle)
  const double* radius;            ///< m
  const double* mass;              ///< kg
  const Index* material;           ///< per particle
  std::size_t n_materials;         ///< the constant columns are n_materials² long, row = first's
  const double* e_star;            ///< E*, Pa
  const double* g_star;            ///< G*, Pa
  const double* beta;              ///< restitution β ≤ 0
  const double* mu_s;              ///< sliding friction
  const double* mu_r;              ///< rolling friction
  double dt;                       ///< s, advances the springs
  bool clip_attractive_normal;
  double* force_on_first;    ///< N (3 per contact)
  double* torque_on_first;   ///< N·m, without rolling resistance (3 per contact)
  double* torque_on_second;  ///< N·m, likewise
  double* normal_force;      ///< F_n, N (repulsive positive)
  double* cdt_first;         ///< μ_r max(F_n, 0) R_i, N·m
  double* cdt_second;        ///< μ_r max(F_n, 0) R_j, N·m
  /// Whether every contact is of the material pair `uniform_pair` (all particles of one
  /// material): the constants are then read once, not gathered per contact. Same results.
  bool uniform = false;
  std::size_t uniform_pair = 0;  ///< row-major index into the constant columns
};

/// The CDT rolling torques of the sphere–sphere contacts, added to the kernel's torques:
/// τ = −μ_r F_n R s ω/|ω| per side, s the particle's limit scale; none while |ω| < 1e-12.
struct CdtKernelArgs {
  const Index* first;
  const Index* second;
  const double* angular_velocity;  ///< rad/s (3 per particle)
  const double* spin;              ///< |ω| per particle, rad/s
  const double* scale;             ///< the limit's scale per particle (1: unlimited)
  const double* cdt_first;         ///< magnitudes from the pair kernel, N·m
  const double* cdt_second;
  double* torque_on_first;   ///< N·m (3 per contact; added to)
  double* torque_on_second;  ///< N·m (3 per contact; added to)
};

/// Adds the CDT torques of the contacts in [begin, end); bit-identical on every instruction set.
void add_cdt_range(KernelIsa isa, const CdtKernelArgs& a, std::size_t begin, std::size_t end);

/// Evaluates the contacts in [begin, end). Bit-identical on every instruction set and for any
/// split into ranges (no contraction, the same IEEE operations in the same order as
/// contact_law.hpp's scalar law); tests/plugins/hertz_mindlin/test_pair_kernel.cpp checks it.
void evaluate_pair_range(KernelIsa isa, const PairKernelArgs& a, std::size_t begin,
                         std::size_t end);

}  // namespace pelletdem::hertz_mindlin
