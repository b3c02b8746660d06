// SPDX-License-Identifier: MIT
#pragma once
/// Final acceptance check of a generated packing (docs/theory.md §5.1, test T17).
#include <pelletdem/packing_generator.hpp>
#include <string>
#include <vector>

#include "cylinder_domain.hpp"

namespace pelletdem::cylinder_packing {

struct PackingCheck {
  double porosity = 1.0;         ///< 1 - Σ(4/3)π r³ / (π R_c² H)
  double min_gap_ratio = 0.0;    ///< min over close pairs of d_ij / (r_i + r_j) (infinity if none)
  std::size_t outside = 0;       ///< spheres not fully inside the cylinder
  std::size_t out_of_range = 0;  ///< radii outside [r_min, r_max]
  /// Empty if the packing is valid, else the first violation in words.
  std::string violation;
};

/// Checks radii, containment (exact), non-overlap (d_ij >= r_i + r_j) and porosity
/// within `porosity_tolerance` of `target_porosity`.
PackingCheck check_packing(const std::vector<Sphere>& spheres, const CylinderDomain& domain,
                           double r_min, double r_max, double target_porosity,
                           double porosity_tolerance);

}  // namespace pelletdem::cylinder_packing
