// SPDX-License-Identifier: MIT
#pragma once
/// End-face settling (docs/theory.md §5.3 step 4, ambiguity A23).
#include <vector>

#include "cylinder_domain.hpp"

namespace pelletdem::cylinder_packing {

/// Moves every sphere whose centre lies within `depth` (m) of an end plane axially
/// towards that plane as far as it can go without touching a sphere below it (the
/// plane side), lowest first, so many spheres end up touching the plates. Keeps
/// d_ij >= (r_i + r_j)(1 + kPairMargin) and containment. Returns the number moved.
std::size_t settle_end_faces(std::vector<Vec3>& x, const std::vector<double>& r,
                             const CylinderDomain& domain, double depth);

}  // namespace pelletdem::cylinder_packing
