// SPDX-License-Identifier: MIT
#pragma once
/// Contact detection for a run of kernel plates over the threads: the contacts `Plane::detect`
/// appends for each plate in turn, in the same order and with the same bits.
#include <cstdint>
#include <vector>

#include "pelletdem/contact_batch.hpp"
#include "pelletdem/geometry.hpp"
#include "pelletdem/particle_store.hpp"

namespace pelletdem {

/// Appends to `out` the contacts of plates[q] (wall index first_wall + q) for q in order, each
/// plate's in particle order, skipping the particles flagged in `skip` (indexed by particle;
/// empty: none). Fixed chunks of particles, counted then filled at their offsets, so the
/// thread count never changes the batch.
void detect_plates(const ParticleStore& particles, const std::vector<const Plane*>& plates,
                   Index first_wall, const std::vector<std::uint8_t>& skip, WallContactBatch& out);

}  // namespace pelletdem
