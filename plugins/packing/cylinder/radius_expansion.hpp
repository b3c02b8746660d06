// SPDX-License-Identifier: MIT
#pragma once
/// Algorithm A of docs/theory.md §5.2: constructive radius expansion on Poisson-disk nodes.
#include <cstdint>
#include <pelletdem/packing_generator.hpp>
#include <vector>

#include "cylinder_domain.hpp"

namespace pelletdem::cylinder_packing {

struct ExpansionSettings {
  double delta_radius_factor = 0.2;    ///< Δf, growth step in units of r_nom
  double min_radius_factor = 0.7;      ///< lower radius factor of the GiD tool
  double max_radius_factor = 1.3;      ///< upper radius factor of the GiD tool
  int max_iterations = 900;            ///< K_max expansion sweeps
  int poisson_candidates = 30;         ///< Bridson's k
  int nominal_radius_iterations = 12;  ///< bisection steps of the outer r_nom loop
};

struct ExpansionResult {
  std::vector<Sphere> spheres;
  double porosity = 1.0;        ///< reached void fraction
  double nominal_radius = 0.0;  ///< r_nom of the returned packing, m
  double node_spacing = 0.0;    ///< Poisson-disk spacing h, m
};

/// Runs Algorithm A for N spheres with radii in [r_min, r_max], adjusting r_nom (outer
/// bisection) to approach `target_porosity`. Returns the packing closest to the target;
/// the caller decides whether its porosity is acceptable. Throws std::runtime_error if
/// no r_nom gives N nodes.
ExpansionResult expand_radii(std::size_t count, double r_min, double r_max, double target_porosity,
                             const CylinderDomain& domain, const ExpansionSettings& settings,
                             std::uint64_t seed);

}  // namespace pelletdem::cylinder_packing
