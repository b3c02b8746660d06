// SPDX-License-Identifier: MIT
#pragma once
/// Cache-friendly particle order: spheres sorted along a Morton (Z-order) curve of a cubic
/// grid, so that neighbours, and the two ends of a bond, sit close together in memory.
#include <cstddef>
#include <vector>

#include "pelletdem/types.hpp"

namespace pelletdem {

/// Permutation of [0, n) that visits the positions in Morton order of cells of edge `cell`
/// (m); ties keep the input order, so the result is deterministic.
std::vector<std::size_t> spatial_order(const std::vector<Vec3>& positions, double cell);

}  // namespace pelletdem
