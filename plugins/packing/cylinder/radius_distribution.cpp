// SPDX-License-Identifier: MIT
// Radius distribution of docs/theory.md §5.3 step 1: r = r_min + (r_max - r_min)·u^p with the
// exponent p found by bisection (in log p) so the spheres' total volume is the
// target solid volume φ_s·V_cyl; p < 1 favours large spheres. The extreme draws are
// then pinned to r_min and r_max and p is re-solved for the remaining spheres.
#include "radius_distribution.hpp"

#include <algorithm>
#include <cmath>

#include "cylinder_domain.hpp"

namespace pelletdem::cylinder_packing {
namespace {

double radius_of(double u, double r_min, double r_max, double p) {
  return std::min(r_max, std::max(r_min, r_min + (r_max - r_min) * std::pow(u, p)));
}

double total_volume(const std::vector<double>& u, const std::vector<std::size_t>& which,
                    double r_min, double r_max, double p) {
  double v = 0.0;
  for (const std::size_t k : which) v += sphere_volume(radius_of(u[k], r_min, r_max, p));
  return v;
}

/// Exponent p with total_volume(p) = target (volume falls as p grows); clamped to [1e-9, 1e9].
double solve_exponent(const std::vector<double>& u, const std::vector<std::size_t>& which,
                      double r_min, double r_max, double target) {
  double lo = std::log(1e-9);
  double hi = std::log(1e9);
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (total_volume(u, which, r_min, r_max, std::exp(mid)) > target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return std::exp(0.5 * (lo + hi));
}

}  // namespace

std::vector<double> draw_radii(std::size_t count, double r_min, double r_max, double solid_volume,
                               Rng& rng) {
  std::vector<double> r(count, r_min);
  if (count == 0 || r_max <= r_min) return r;
  std::vector<double> u(count);
  // u in (0, 1]: u = 0 would make u^p = 0 for every p.
  for (double& value : u) value = 1.0 - rng.uniform();
  std::vector<std::size_t> all(count);
  for (std::size_t k = 0; k < count; ++k) all[k] = k;
  double p = solve_exponent(u, all, r_min, r_max, solid_volume);
  if (count >= 3) {
    const auto [lo_it, hi_it] = std::minmax_element(u.begin(), u.end());
    const auto k_min = static_cast<std::size_t>(lo_it - u.begin());
    const auto k_max = static_cast<std::size_t>(hi_it - u.begin());
    std::vector<std::size_t> rest;
    rest.reserve(count - 2);
    for (std::size_t k = 0; k < count; ++k) {
      if (k != k_min && k != k_max) rest.push_back(k);
    }
    const double rest_target = solid_volume - sphere_volume(r_min) - sphere_volume(r_max);
    const double n_rest = static_cast<double>(rest.size());
    // Pin only where the other spheres can still carry the remaining volume.
    if (rest_target > n_rest * sphere_volume(r_min) &&
        rest_target < n_rest * sphere_volume(r_max)) {
      p = solve_exponent(u, rest, r_min, r_max, rest_target);
      for (const std::size_t k : rest) r[k] = radius_of(u[k], r_min, r_max, p);
      r[k_min] = r_min;
      r[k_max] = r_max;
      return r;
    }
  }
  for (std::size_t k = 0; k < count; ++k) r[k] = radius_of(u[k], r_min, r_max, p);
  return r;
}

}  // namespace pelletdem::cylinder_packing
