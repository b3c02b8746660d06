// SPDX-License-Identifier: MIT
#pragma once
/// Parameters of the cylinder packing generator (schema
/// schemas/plugins/cylinder_packing.schema.json), read and checked for feasibility.
#include <cstddef>
#include <nlohmann/json_fwd.hpp>

#include "growth_relaxation.hpp"
#include "radius_expansion.hpp"

namespace pelletdem::cylinder_packing {

enum class Algorithm { growth_relaxation, radius_expansion };

struct Parameters {
  std::size_t count = 0;             ///< N
  double diameter = 6e-3;            ///< m
  double length = 20e-3;             ///< m
  double min_radius = 0.0;           ///< m
  double max_radius = 0.0;           ///< m
  double porosity = 0.5;             ///< target void fraction of the cylinder
  double porosity_tolerance = 0.01;  ///< accepted |reached - target| (void fraction)
  Algorithm algorithm = Algorithm::growth_relaxation;
  bool end_face_settling = true;
  double settling_depth = 2.0;  ///< in units of max_radius
  GrowthSettings growth;
  ExpansionSettings expansion;

  CylinderDomain domain() const { return CylinderDomain{0.5 * diameter, length}; }
  double solid_volume() const { return (1.0 - porosity) * domain().volume(); }
};

/// Reads every key (defaults must already be filled in) and checks the combination.
/// Throws InputError("/<key>", rule) for a missing, mistyped or infeasible parameter.
Parameters read_parameters(const nlohmann::json& params);

}  // namespace pelletdem::cylinder_packing
