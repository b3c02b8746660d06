// SPDX-License-Identifier: MIT
#pragma once
/// Analysis of a compression curve, shared by simulated and measured curves
/// (docs/theory.md §7.3–7.5): peak stress, strain at peak, and Young's modulus from the
/// linear part by the sliding-window rule of docs/theory.md §7.5:
///   for s = 0.10, 0.15, …, 0.60 the window runs from the first pre-peak sample with
///   σ ≥ s·σ_f to the first with σ ≥ (s + 0.30)·σ_f; windows of ≥ 5 samples are fitted
///   by ordinary least squares σ = a + E·ε; E_p is the largest slope. The secant
///   modulus between 20 % and 50 % of σ_f is reported as a diagnostic.
#include <nlohmann/json.hpp>
#include <vector>

namespace pelletdem {

struct CurvePoint {
  double strain;  ///< -
  double stress;  ///< Pa
};

struct ModulusSettings {
  double window = 0.30;     ///< window height as a fraction of σ_f
  double start_min = 0.10;  ///< first window start, fraction of σ_f
  double start_max = 0.60;  ///< last window start
  double start_step = 0.05;
  std::size_t min_samples = 5;
};

struct CurveAnalysis {
  bool valid = false;
  std::size_t peak_index = 0;
  double peak_stress = 0.0;        ///< Pa
  double strain_at_peak = 0.0;     ///< -
  double youngs_modulus = 0.0;     ///< Pa (0 if no window had enough samples)
  double modulus_intercept = 0.0;  ///< Pa, the fit's a
  double modulus_r2 = 0.0;
  double window_start = 0.0, window_end = 0.0;  ///< fractions of σ_f of the chosen window
  double window_strain_begin = 0.0, window_strain_end = 0.0;
  double secant_modulus = 0.0;  ///< Pa, between 20 % and 50 % of σ_f
  nlohmann::json to_json() const;
};

CurveAnalysis analyze_curve(const std::vector<CurvePoint>& curve,
                            const ModulusSettings& settings = {});

}  // namespace pelletdem
