// SPDX-License-Identifier: MIT
#pragma once
/// The experiment drawn on a run's stress–strain figure (`pelletdem run --experiment FILE`):
/// a measured force–displacement curve (CSV `displacement_m,force_N`, converted to stress and
/// strain with the run's specimen size and the paper's Eqs. 1–4, as `pelletdem analyze` does),
/// or Table-4-style KPIs (mean ± σ of σ_f, ε_f and E: a box and the slope E ± σ).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pelletdem/compression_analysis.hpp"
#include "pelletdem/experiment_targets.hpp"
#include "pelletdem/measured_curve.hpp"

namespace pelletdem {

struct ExperimentOverlay {
  std::string label;                              ///< legend text
  std::optional<Target> stress, strain, modulus;  ///< SI (Table-4 style)
  std::vector<CurvePoint> curve;                  ///< a measured curve (strain, stress in Pa)
};

/// Reads `file` for a `test` ("uniaxial" or "diametrical") on a specimen `g`: a .csv is a
/// measured curve; a .json is one Table 4 entry or a file of them (data/paper_tables.json),
/// the entry chosen by `pellet` (required when the file holds several). Errors are
/// InputError("--experiment", …) naming what is wrong.
ExperimentOverlay read_experiment(const std::filesystem::path& file, const std::string& pellet,
                                  const std::string& test, const SpecimenGeometry& g);

/// The summary's "experiment" object: the file, and the z-score (simulated − mean)/σ of each
/// KPI the experiment gives (a measured curve: its own KPIs by analyze_curve).
nlohmann::json experiment_summary(const ExperimentOverlay& e, const std::filesystem::path& file,
                                  const CurveAnalysis& simulated);

}  // namespace pelletdem
