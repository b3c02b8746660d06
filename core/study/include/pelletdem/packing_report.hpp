// SPDX-License-Identifier: MIT
#pragma once
/// Statistics of a packing: count, radius range, solid volume, porosity in a
/// cylinder, density for a target mass, coordination numbers at given CRMs,
/// and the radius distribution as cumulative mass fractions (paper Fig. 5).
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "pelletdem/packing_generator.hpp"

namespace pelletdem {

struct CylinderContainer {
  double diameter = 0.0;  ///< m
  double length = 0.0;    ///< m
  double volume() const { return kPi * 0.25 * diameter * diameter * length; }
};

/// Cumulative mass fraction (equal density) at each distinct radius, ascending.
std::vector<std::pair<double, double>> cumulative_mass_fractions(
    const std::vector<Sphere>& spheres);

/// The report as JSON (SI units in the keys). CN = bonds/particles at each CRM.
nlohmann::json packing_report(const std::vector<Sphere>& spheres,
                              const std::optional<CylinderContainer>& container,
                              std::optional<double> target_mass, const std::vector<double>& crms);

}  // namespace pelletdem
