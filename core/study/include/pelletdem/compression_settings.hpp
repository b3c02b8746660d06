// SPDX-License-Identifier: MIT
#pragma once
/// The settings of a uniaxial or diametrical compression (`/protocol` of a scenario; the
/// protocol itself: compression_protocol.hpp, docs/theory.md §7).
#include <string>

namespace pelletdem {

struct CompressionSettings {
  bool diametrical = false;
  double closing_speed = 0.01;  ///< m/s, relative (or per plate with each_plate)
  bool each_plate = false;      ///< closing_speed applies to each plate (docs/theory.md §10 (A16))
  std::string plate_material;
  double sample_every_closing = 0.2e-6;  ///< m of plate closing per sample
  double drop_fraction = 0.2;
  int drop_samples = 5;
  double min_failure_strain = 0.005;  ///< the drop criterion is armed beyond this strain
  double max_strain = 0.3;
  double pellet_diameter = 6e-3;  ///< m, nominal (stress formulas)
  double pellet_length = 20e-3;   ///< m, nominal
};

}  // namespace pelletdem
