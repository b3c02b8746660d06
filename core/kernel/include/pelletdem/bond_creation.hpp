// SPDX-License-Identifier: MIT
#pragma once
/// Bond creation (docs/theory.md §3.1, §6): one bond for every unordered pair whose
/// contact-radius-multiplied spheres overlap, d < CRM·(r_i + r_j); and the
/// exact CRM that reaches a target coordination number (bonds per particle).
#include <vector>

#include "pelletdem/bond_model.hpp"

namespace pelletdem {

/// Pairs (i < j, sorted) with d_ij < crm·(r_i + r_j).
std::vector<std::pair<Index, Index>> find_bond_pairs(const ParticleStore& particles, double crm);

/// Pairs (i < j, sorted) of the particles with the stable ids of each entry of `ids` (an
/// imported bond list). Throws std::invalid_argument for an id no particle has, a pair of one
/// particle, or a pair listed twice.
std::vector<std::pair<Index, Index>> pairs_of_ids(
    const ParticleStore& particles,
    const std::vector<std::pair<std::uint64_t, std::uint64_t>>& ids);

/// The CRM giving exactly round(target_cn · N) bonds: midway between the two sorted distance
/// ratios around that count (docs/theory.md §6). Throws std::invalid_argument if the CRM would be <
/// 1 or the count cannot be reached with CRM ≤ max_crm.
double crm_for_coordination_number(const ParticleStore& particles, double target_cn,
                                   double max_crm = 3.0);

/// Distance ratios d_ij/(r_i + r_j) of all pairs with ratio < max_ratio, sorted ascending.
std::vector<double> sorted_distance_ratios(const ParticleStore& particles, double max_ratio);

}  // namespace pelletdem
