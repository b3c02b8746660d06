// SPDX-License-Identifier: MIT
#pragma once
/// A measured force–displacement curve (CSV with columns displacement_m and
/// force_N) turned into stress–strain with the same formulas as the simulated
/// compression (paper Eqs. 1–4), for `pelletdem analyze`.
#include <filesystem>

#include "pelletdem/compression_analysis.hpp"

namespace pelletdem {

struct SpecimenGeometry {
  bool diametrical = false;
  double diameter = 6e-3;  ///< m
  double length = 20e-3;   ///< m
};

/// Reads the CSV; errors name the line (InputError with pointer "<file>").
std::vector<CurvePoint> read_measured_curve(const std::filesystem::path& file,
                                            const SpecimenGeometry& g);

}  // namespace pelletdem
