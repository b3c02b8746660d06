// SPDX-License-Identifier: MIT
#pragma once
/// Bond creation (spec §3.1, §6): one bond for every unordered pair whose
/// contact-radius-multiplied spheres overlap, d < CRM·(r_i + r_j); and the
/// exact CRM that reaches a target coordination number (bonds per particle).
#include <vector>

#include "pelletdem/bond_model.hpp"

namespace pelletdem {

/// Pairs (i < j, sorted) with d_ij < crm·(r_i + r_j).
std::vector<std::pair<Index, Index>> find_bond_pairs(const ParticleStore& particles, double crm);

/// Distance ratios d_ij/(r_i + r_j) of all pairs with ratio < max_ratio, sorted ascending.
std::vector<double> sorted_distance_ratios(const ParticleStore& particles, double max_ratio);

}  // namespace pelletdem
