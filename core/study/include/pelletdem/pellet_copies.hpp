// SPDX-License-Identifier: MIT
#pragma once
/// Beds of pellets (`/particles/copies`, docs/theory.md §5.7): one packing — a pellet from a file
/// or a generator — copied `count` times into a box, each copy turned by its own uniformly random
/// rotation and placed in its own slot of a cubic lattice of slots (slots chosen at random), so
/// copies never overlap and never bond to each other (their spheres stay at least four
/// maximum radii apart, more than any CRM ≤ 3 bonds). Everything comes from the seed.
#include <cstdint>
#include <vector>

#include "pelletdem/packing_generator.hpp"

namespace pelletdem {

struct PelletCopies {
  std::uint64_t count = 1;
  Vec3 region_min = Vec3::Zero(), region_max = Vec3::Zero();  ///< m: the box the copies fill
  std::uint64_t seed = 1;
};

/// The side of a copy's slot, m: twice the radius of the ball about the pellet's centroid that
/// holds every sphere, plus four largest radii.
double pellet_slot(const std::vector<Sphere>& pellet);

/// The copies' spheres, copy after copy (copy k's sphere j at k·n + j), and their ids
/// (k·(max id + 1) + id, so every copy keeps its pellet's ids apart from the others'). Throws
/// InputError("/particles/copies/count", …) when the region has fewer slots than copies, naming
/// how many fit and the slot size.
std::vector<Sphere> copy_pellets(const std::vector<Sphere>& pellet, std::vector<std::uint64_t>& ids,
                                 const PelletCopies& copies);

/// The Morton order of a packing's spheres (cells of twice the largest radius): a permutation
/// of [0, spheres.size()).
std::vector<std::size_t> packing_order(const std::vector<Sphere>& spheres);

/// The memory order of a bed of `copy_pellets` output: pellet by pellet, each copy's spheres kept
/// together in the pellet's own Morton order (cells of 2·r_max), the copies visited in Morton
/// order of their centroids (cells of one slot). A whole-bed Morton order interleaves the copies
/// and splits every pellet's bonds over the bed's memory (docs/performance.md, "Beds of
/// pellets"). Returns a permutation of [0, bed.size()).
std::vector<std::size_t> bed_order(const std::vector<Sphere>& pellet,
                                   const std::vector<Sphere>& bed);

}  // namespace pelletdem
