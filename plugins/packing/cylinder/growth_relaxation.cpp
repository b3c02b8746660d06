// SPDX-License-Identifier: MIT
// Algorithm B — growth with overlap relaxation (docs/theory.md §5.3; a purely geometric
// collective-rearrangement scheme in the spirit of Jodrey & Tory 1985, Phys. Rev. A 32,
// 2347, where overlaps of inflated spheres are relaxed while the true radius grows):
//  * centres start uniform in each sphere's admissible region (overlaps allowed);
//  * all radii are scaled by s, growing from s_0 in steps Δs; at every s, Jacobi sweeps
//    over the overlapping pairs move i by -o·w_i·n_ij and j by +o·w_j·n_ij
//    (o = s(r_i + r_j) - d_ij, w_i = r_j³/(r_i³ + r_j³)), applied with a relaxation
//    factor, then every centre is projected back into its admissible region;
//  * a stage has converged when every overlap is below tolerance·s·r_min; a stage that
//    does not converge within max_sweeps is restored to the last converged state and Δs
//    halved; below min_scale_step the target is reported as too dense.
// Deviations from docs/theory.md §5.3's numbers, chosen by measurement on the Table 3 rows: the
// stage tolerance is loose (1e-3 instead of 1e-6, whose slow tail made the 5683 row
// stall at 44.9 % porosity after 250 s) and the last stage runs at
// s_final = (1 + 1e-9)/(1 - tolerance/2) > 1 instead of 1, so its converged state is
// overlap-free at s = 1 with d_ij >= (r_i + r_j)(1 + 1e-9) without any radius
// shrinking (the overlaps are those of slightly inflated spheres, as in Jodrey–Tory);
// max_sweeps is 5000 instead of 2000 (fewer restored stages on the 5683 row). Optional
// end layers: the spheres that start nearest to each plate are held on it during growth
// (flat end faces, docs/theory.md §10 (A23)).
#include "growth_relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pair_list.hpp"

namespace pelletdem::cylinder_packing {

bool relax_overlaps(std::vector<Vec3>& x, const std::vector<double>& radii, double scale,
                    const CylinderDomain& domain, double relaxation_factor, double tolerance_abs,
                    int max_sweeps, std::uint64_t& sweeps, const std::vector<signed char>* plate) {
  const std::size_t n = x.size();
  const double r_max = *std::max_element(radii.begin(), radii.end());
  const double skin = 0.25 * scale * r_max;
  std::vector<double> cube(n);
  for (std::size_t k = 0; k < n; ++k) cube[k] = radii[k] * radii[k] * radii[k];
  std::vector<Vec3> move(n, Vec3::Zero());
  const double inflate = scale * (1.0 + 2.0 * kPairMargin);
  PairList list;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    if (list.scale() != inflate || list.stale(x)) list.build(x, radii, inflate, skin, domain);
    ++sweeps;
    double max_overlap = 0.0;
    for (auto& m : move) m.setZero();
    for (const auto& pair : list.pairs()) {
      const Vec3 dx = x[pair.j] - x[pair.i];
      const double contact = inflate * (radii[pair.i] + radii[pair.j]);
      const double d2 = dx.squaredNorm();
      if (d2 >= contact * contact) continue;
      const double d = std::sqrt(d2);
      const double overlap = contact - d;
      max_overlap = std::max(max_overlap, overlap);
      const Vec3 normal = d > 0.0 ? Vec3(dx / d) : Vec3(0.0, 0.0, 1.0);
      const double w_i = cube[pair.j] / (cube[pair.i] + cube[pair.j]);
      move[pair.i] -= (overlap * w_i) * normal;
      move[pair.j] += (overlap * (1.0 - w_i)) * normal;
    }
    if (max_overlap < tolerance_abs) return true;
    for (std::size_t k = 0; k < n; ++k) {
      x[k] += relaxation_factor * move[k];
      domain.project(x[k], scale * radii[k]);
    }
    if (plate != nullptr) {
      for (std::size_t k = 0; k < n; ++k) {
        if ((*plate)[k] < 0) x[k].z() = domain.min_z(scale * radii[k]);
        if ((*plate)[k] > 0) x[k].z() = domain.max_z(scale * radii[k]);
      }
    }
  }
  return false;
}

std::vector<Vec3> grow_and_relax(const std::vector<double>& radii, const CylinderDomain& domain,
                                 const GrowthSettings& settings, Rng& rng, GrowthStats* stats) {
  const std::size_t n = radii.size();
  GrowthStats local;
  GrowthStats& st = stats != nullptr ? *stats : local;
  std::vector<Vec3> x(n);
  for (std::size_t k = 0; k < n; ++k) {
    // Uniform in the admissible disc and height range of sphere k at full size.
    const double rho = domain.max_rho(radii[k]) * std::sqrt(rng.uniform());
    const double phi = 2.0 * kPi * rng.uniform();
    const double z = rng.uniform(domain.min_z(radii[k]), domain.max_z(radii[k]));
    x[k] = Vec3(rho * std::cos(phi), rho * std::sin(phi), z);
  }
  const double r_min = *std::min_element(radii.begin(), radii.end());
  // End layers: the spheres starting nearest to each plate, up to the requested area share.
  std::vector<signed char> plate(n, 0);
  if (settings.end_layer_fraction > 0.0) {
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return x[a].z() < x[b].z(); });
    const double budget = settings.end_layer_fraction * domain.radius * domain.radius;
    double bottom = 0.0;
    double top = 0.0;
    for (std::size_t k = 0; k < n / 2 && bottom + radii[order[k]] * radii[order[k]] <= budget;
         ++k) {
      bottom += radii[order[k]] * radii[order[k]];
      plate[order[k]] = -1;
    }
    for (std::size_t k = 0;
         k < n / 2 && top + radii[order[n - 1 - k]] * radii[order[n - 1 - k]] <= budget; ++k) {
      top += radii[order[n - 1 - k]] * radii[order[n - 1 - k]];
      plate[order[n - 1 - k]] = 1;
    }
  }
  const std::vector<signed char>* held = settings.end_layer_fraction > 0.0 ? &plate : nullptr;
  double solid = 0.0;
  for (const double r : radii) solid += sphere_volume(r);
  auto porosity_at = [&](double s) { return 1.0 - s * s * s * solid / domain.volume(); };

  double s_done = std::min(1.0, settings.initial_scale);
  if (!relax_overlaps(x, radii, s_done, domain, settings.relaxation_factor,
                      settings.tolerance * s_done * r_min, 10 * settings.max_sweeps, st.sweeps,
                      held)) {
    std::ostringstream msg;
    msg << "cylinder_packing growth_relaxation: the initial stage s = " << s_done
        << " did not converge; lower growth_initial_scale";
    throw std::runtime_error(msg.str());
  }
  ++st.stages;
  std::vector<Vec3> saved = x;
  double step = settings.scale_step;
  // Final scale: converged there, every pair keeps d_ij >= (r_i + r_j)(1 + kPairMargin) at s = 1.
  const double s_final = (1.0 + kPairMargin) / (1.0 - 0.5 * settings.tolerance);
  while (s_done < s_final) {
    const double s = std::min(s_final, s_done + step);
    if (relax_overlaps(x, radii, s, domain, settings.relaxation_factor,
                       settings.tolerance * s * r_min, settings.max_sweeps, st.sweeps, held)) {
      saved = x;
      s_done = s;
      ++st.stages;
    } else {
      x = saved;
      ++st.failed_stages;
      step *= 0.5;
      if (step < settings.min_scale_step) {
        std::ostringstream msg;
        msg.precision(4);
        msg << "cylinder_packing growth_relaxation: target too dense; growth stalled at scale "
            << s_done << ", reached porosity " << 100.0 * porosity_at(s_done) << " % (target "
            << 100.0 * porosity_at(1.0) << " %)";
        throw std::runtime_error(msg.str());
      }
    }
  }
  return x;
}

}  // namespace pelletdem::cylinder_packing
