// SPDX-License-Identifier: MIT
#pragma once
/// Radii with a prescribed total solid volume (docs/theory.md §5.3 step 1).
#include <cstddef>
#include <pelletdem/random.hpp>
#include <vector>

namespace pelletdem::cylinder_packing {

/// N radii r_i = r_min + (r_max - r_min)·u_i^p, u_i ~ U(0,1), with the exponent p
/// solved so that Σ (4/3)π r_i³ equals `solid_volume`; the smallest radius is then
/// pinned to r_min and the largest to r_max and p is re-solved for the others.
/// Requires N·v(r_min) <= solid_volume <= N·v(r_max).
std::vector<double> draw_radii(std::size_t count, double r_min, double r_max, double solid_volume,
                               Rng& rng);

}  // namespace pelletdem::cylinder_packing
