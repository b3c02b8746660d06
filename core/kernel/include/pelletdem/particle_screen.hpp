// SPDX-License-Identifier: MIT
#pragma once
/// A quick screen of every particle before the checks a step runs every 16 steps
/// (Simulation::remove_escaped_particles and Simulation::check_health; README, "summary.json"):
/// one branch-free pass over the threads, with no square root, that can only over-report. A
/// flag sends the caller to that check's exact serial loop, which finds the first particle at
/// fault and words the error; no flag means the loop would have found nothing.
#include <cstddef>
#include <cstdint>

#include "pelletdem/particle_store.hpp"

namespace pelletdem {

struct ParticleScreen {
  bool outside = false;    ///< a live particle may lie outside the domain
  bool unhealthy = false;  ///< a live particle may be outside, non-finite or too fast
};

/// `removed` holds `removed_count` flags (the particles past it are live); `lo`, `hi` the domain;
/// "too fast" is the check's |v|·dt > r/2, screened as |v|²·dt² > (r/2)²·(1 − 1e-6).
ParticleScreen screen_particles(const ParticleStore& particles, const std::uint8_t* removed,
                                std::size_t removed_count, const Vec3& lo, const Vec3& hi,
                                double dt);

}  // namespace pelletdem
