// SPDX-License-Identifier: MIT
#pragma once
/// stress_strain.png and .svg of a compression run (gnuplot; README "Figures").
///
/// The strain axis is the running maximum of the overlap-corrected strain of curve.csv
/// (docs/theory.md §7.4): that strain can step back a little when bonds break and the plate
/// overlap relaxes, and a curve drawn against it would double back; the KPIs use each sample's
/// own strain. The modulus fit is drawn as its line, extended below and above its window, over
/// the shaded window it was fitted in; the peak is marked with its label to the left, inside
/// the axes.
#include <filesystem>
#include <string>

#include "pelletdem/compression_analysis.hpp"
#include "pelletdem/experiment_overlay.hpp"

namespace pelletdem {

struct StressStrainFigure {
  std::filesystem::path curve_csv;  ///< curve.csv (strain column 7, stress_Pa column 8)
  std::filesystem::path png, svg;   ///< svg may be empty (PNG only)
  std::filesystem::path script;     ///< the gnuplot script saved here (may be empty)
  std::string title;
  double peak_plot_strain = 0.0;  ///< the plotted (running maximum) strain at the peak sample
  const ExperimentOverlay* experiment = nullptr;  ///< drawn under the curve when given
};

/// Draws the figure; false if gnuplot is unavailable or failed (no figure, not an error).
bool plot_stress_strain(const StressStrainFigure& figure, const CurveAnalysis& analysis);

}  // namespace pelletdem
