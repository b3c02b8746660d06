// SPDX-License-Identifier: MIT
#pragma once
/// Stable time step of a bond network (docs/theory.md §1.3): the element-eigenvalue (Irons/Fried)
/// bound. For each bond, λ_b = λ_max(M̃^−½ K_b M̃^−½) with the lumped mass shares
/// M̃ = diag(m_α/z_α ×3, I_α/z_α ×3, m_β/z_β ×3, I_β/z_β ×3), z = bonds of the particle;
/// then ω_max² ≤ max_b λ_b and Δt_crit = 2/ω_max.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "pelletdem/bond_model.hpp"

namespace pelletdem {

/// Explicit (velocity Verlet) limit of one mode of angular frequency ω (rad/s) and damping ratio
/// ξ, with the dashpot on the half-step velocity: Δt < (2/ω)(sqrt(1+ξ²) − ξ) (the Jury condition;
/// docs/theory.md §1.3). Used for bonds and contacts alike.
inline double damped_step_limit(double omega, double xi) {
  return 2.0 / omega * (std::sqrt(1.0 + xi * xi) - xi);
}

/// Number of bonds of every particle (z), as doubles for the mass shares.
std::vector<double> bonds_per_particle(const ParticleStore& particles, const BondStore& bonds);

/// λ_max of one bond's 12×12 stiffness (DOF [d_α θ_α d_β θ_β]) with the lumped mass shares.
double bond_eigenvalue_bound(const Eigen::Matrix<double, 12, 12>& stiffness,
                             const ParticleStore& particles, Index alpha, Index beta,
                             const std::vector<double>& bonds_of);

}  // namespace pelletdem
