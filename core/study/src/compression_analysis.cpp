// SPDX-License-Identifier: MIT
#include "pelletdem/compression_analysis.hpp"

#include <cmath>

namespace pelletdem {
namespace {

/// First index in [0, end] with stress ≥ level, or end + 1.
std::size_t first_at_or_above(const std::vector<CurvePoint>& c, std::size_t end, double level) {
  for (std::size_t k = 0; k <= end; ++k) {
    if (c[k].stress >= level) return k;
  }
  return end + 1;
}

}  // namespace

CurveAnalysis analyze_curve(const std::vector<CurvePoint>& c, const ModulusSettings& s) {
  CurveAnalysis a;
  if (c.empty()) return a;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c[k].stress > c[a.peak_index].stress) a.peak_index = k;
  }
  a.peak_stress = c[a.peak_index].stress;
  a.strain_at_peak = c[a.peak_index].strain;
  a.valid = a.peak_stress > 0.0;
  if (!a.valid) return a;
  const std::size_t end = a.peak_index;
  const int windows =
      static_cast<int>(std::floor((s.start_max - s.start_min) / s.start_step + 1e-9)) + 1;
  for (int w = 0; w < windows; ++w) {
    const double start = s.start_min + w * s.start_step;
    const std::size_t lo = first_at_or_above(c, end, start * a.peak_stress);
    const std::size_t hi = first_at_or_above(c, end, (start + s.window) * a.peak_stress);
    if (lo > end || hi > end || hi < lo || hi - lo + 1 < s.min_samples) continue;
    // Ordinary least squares σ = a + E ε over [lo, hi], centred for accuracy.
    const double n = static_cast<double>(hi - lo + 1);
    double mx = 0.0, my = 0.0;
    for (std::size_t k = lo; k <= hi; ++k) {
      mx += c[k].strain;
      my += c[k].stress;
    }
    mx /= n;
    my /= n;
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    for (std::size_t k = lo; k <= hi; ++k) {
      const double dx = c[k].strain - mx, dy = c[k].stress - my;
      sxx += dx * dx;
      sxy += dx * dy;
      syy += dy * dy;
    }
    if (sxx <= 0.0) continue;
    const double slope = sxy / sxx;
    if (slope > a.youngs_modulus) {
      a.youngs_modulus = slope;
      a.modulus_intercept = my - slope * mx;
      a.modulus_r2 = syy > 0.0 ? sxy * sxy / (sxx * syy) : 1.0;
      a.window_start = start;
      a.window_end = start + s.window;
      a.window_strain_begin = c[lo].strain;
      a.window_strain_end = c[hi].strain;
    }
  }
  const std::size_t k20 = first_at_or_above(c, end, 0.2 * a.peak_stress);
  const std::size_t k50 = first_at_or_above(c, end, 0.5 * a.peak_stress);
  if (k20 <= end && k50 <= end && c[k50].strain > c[k20].strain) {
    a.secant_modulus = (c[k50].stress - c[k20].stress) / (c[k50].strain - c[k20].strain);
  }
  return a;
}

nlohmann::json CurveAnalysis::to_json() const {
  return {{"peak_stress_Pa", peak_stress},
          {"strain_at_peak", strain_at_peak},
          {"youngs_modulus_Pa", youngs_modulus},
          {"modulus_fit",
           {{"intercept_Pa", modulus_intercept},
            {"r_squared", modulus_r2},
            {"window_fraction_of_peak", {window_start, window_end}},
            {"window_strain", {window_strain_begin, window_strain_end}}}},
          {"secant_modulus_20_50_Pa", secant_modulus}};
}

}  // namespace pelletdem
