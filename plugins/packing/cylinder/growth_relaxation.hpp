// SPDX-License-Identifier: MIT
#pragma once
/// Algorithm B of docs/theory.md §5.3: growth with overlap relaxation.
#include <cstdint>
#include <pelletdem/random.hpp>
#include <vector>

#include "cylinder_domain.hpp"

namespace pelletdem::cylinder_packing {

struct GrowthSettings {
  double initial_scale = 0.6;      ///< s_0
  double scale_step = 0.02;        ///< initial Δs
  double min_scale_step = 1e-5;    ///< give up below this Δs
  double relaxation_factor = 0.8;  ///< fraction of the summed Jacobi moves applied per sweep
  double tolerance = 1e-6;         ///< converged when max overlap < tolerance·s·r_min
  int max_sweeps = 5000;           ///< per stage
  /// Share of each end plate's area (Σ r_i² / R_c²) covered by spheres held on that plate
  /// during growth (the spheres that start nearest to it); 0 disables.
  double end_layer_fraction = 0.5;
};

struct GrowthStats {
  int stages = 0;            ///< converged scale stages
  int failed_stages = 0;     ///< stages restored after hitting max_sweeps
  std::uint64_t sweeps = 0;  ///< Jacobi sweeps in total
};

/// Places spheres of the given radii (m) inside the domain without overlap: random
/// centres, then growth of all radii by a common scale s from s_0 to 1 with overlap
/// relaxation at every stage. Returns the centres. Throws std::runtime_error naming
/// the reached porosity if the stages stall (target too dense).
std::vector<Vec3> grow_and_relax(const std::vector<double>& radii, const CylinderDomain& domain,
                                 const GrowthSettings& settings, Rng& rng,
                                 GrowthStats* stats = nullptr);

/// Jacobi overlap-relaxation sweeps at scale s (radii s·r_i) until the largest overlap is
/// below tolerance_abs (m) or max_sweeps ran; returns true if converged. `sweeps` is incremented.
/// `plate` (optional, per sphere): -1 held on z = 0, +1 held on z = H, 0 free.
bool relax_overlaps(std::vector<Vec3>& x, const std::vector<double>& radii, double scale,
                    const CylinderDomain& domain, double relaxation_factor, double tolerance_abs,
                    int max_sweeps, std::uint64_t& sweeps,
                    const std::vector<signed char>* plate = nullptr);

}  // namespace pelletdem::cylinder_packing
