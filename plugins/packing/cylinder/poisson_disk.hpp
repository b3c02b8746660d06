// SPDX-License-Identifier: MIT
#pragma once
/// Poisson-disk node sets in a cylinder (Bridson 2007), for Algorithm A (docs/theory.md §5.2 step
/// 2).
#include <pelletdem/random.hpp>
#include <pelletdem/types.hpp>
#include <vector>

namespace pelletdem::cylinder_packing {

/// Nodes with pairwise distance >= spacing (m) in {rho <= rho_max, z_lo <= z <= z_hi}:
/// first a 2-D Poisson-disk set on each end plane z = z_lo and z = z_hi, then the
/// volume, grown from those layers. `candidates` is Bridson's k (tries per active node).
std::vector<Vec3> poisson_disk_nodes(double rho_max, double z_lo, double z_hi, double spacing,
                                     int candidates, Rng& rng);

}  // namespace pelletdem::cylinder_packing
