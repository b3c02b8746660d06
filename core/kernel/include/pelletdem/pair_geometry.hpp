// SPDX-License-Identifier: MIT
#pragma once
/// The geometry of the touching sphere pairs the kernel hands to the contact model, for a
/// contiguous range of the batch: with Δx = x_j − x_i,
///   d = sqrt(Δx·Δx),  n = Δx / d (each component divided),  δ_n = (r_i + r_j) − d,
/// vectorised over the range (one variant per instruction set, chosen at run time, all built
/// without contraction, so every variant and the scalar Eigen form agree bit for bit).
#include <cstddef>

#include "pelletdem/kernel_isa.hpp"
#include "pelletdem/types.hpp"

namespace pelletdem {

struct PairGeometryArgs {
  const Index* first;      ///< particle i of each contact
  const Index* second;     ///< particle j
  const double* position;  ///< m (3 per particle, xyz-interleaved)
  const double* radius;    ///< m
  double* normal;          ///< out: unit, i → j (3 per contact)
  double* distance;        ///< out: d, m
  double* overlap;         ///< out: δ_n, m
};

/// Fills normal, distance and overlap of the contacts in [begin, end) with `isa`'s variant.
void pair_geometry_range(KernelIsa isa, const PairGeometryArgs& a, std::size_t begin,
                         std::size_t end);

/// The same with the widest variant this CPU runs.
void pair_geometry_range(const PairGeometryArgs& a, std::size_t begin, std::size_t end);

}  // namespace pelletdem
