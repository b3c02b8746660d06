// SPDX-License-Identifier: MIT
#pragma once
/// Critical time-step estimates (docs/theory.md §1.3).
#include "pelletdem/materials.hpp"
#include "pelletdem/particle_store.hpp"

namespace pelletdem {

/// Rayleigh time step, paper Eq. 20–21, minimised over the particles:
///   Δt_R = π·r·sqrt(ρ/G) / (0.1631·ν + 0.8766),  G = E/(2(1+ν)).
double rayleigh_timestep(const ParticleStore& particles, const MaterialTable& materials);

}  // namespace pelletdem
