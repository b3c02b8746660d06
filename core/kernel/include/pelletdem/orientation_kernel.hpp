// SPDX-License-Identifier: MIT
#pragma once
/// The orientation step of the integrator (docs/theory.md §1.2) over a contiguous range of
/// particles, vectorised: q ← normalise(q + (0, h) ⊗ q), h = (Δt/2)(1 + x²/3) ω with
/// x² = (Δt/2)² |ω|², the rotation by |ω| Δt about ω (world frame) with tan(|ω|Δt/2) taken to
/// fifth order. One variant per instruction set, chosen at run time, all built without
/// contraction, so every variant gives the same bits.
#include <cstddef>

#include "pelletdem/kernel_isa.hpp"
#include "pelletdem/types.hpp"

namespace pelletdem {

/// Turns orientation[i] (w, x, y, z) by angular_velocity[i] (xyz, rad/s) over dt for i in
/// [begin, end), with `isa`'s variant.
void rotate_range(KernelIsa isa, Quaternion* orientation, const Vec3* angular_velocity, double dt,
                  std::size_t begin, std::size_t end);

/// The same with the widest variant this CPU runs.
void rotate_range(Quaternion* orientation, const Vec3* angular_velocity, double dt,
                  std::size_t begin, std::size_t end);

}  // namespace pelletdem
