// SPDX-License-Identifier: MIT
// Acceptance check of docs/theory.md §5.1 / T17: every radius in range, every sphere inside the
// cylinder, no overlapping pair (cell-grid pair search at the physical radii), and
// the porosity within the tolerance of the target.
#include "packing_check.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

#include "pair_list.hpp"

namespace pelletdem::cylinder_packing {

PackingCheck check_packing(const std::vector<Sphere>& spheres, const CylinderDomain& domain,
                           double r_min, double r_max, double target_porosity,
                           double porosity_tolerance) {
  PackingCheck c;
  std::vector<Vec3> x(spheres.size());
  std::vector<double> r(spheres.size());
  double solid = 0.0;
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    x[k] = spheres[k].position;
    r[k] = spheres[k].radius;
    solid += sphere_volume(r[k]);
    if (!(r[k] >= r_min && r[k] <= r_max)) ++c.out_of_range;
    if (!domain.contains(x[k], r[k])) ++c.outside;
  }
  c.porosity = 1.0 - solid / domain.volume();
  c.min_gap_ratio = std::numeric_limits<double>::infinity();
  std::size_t overlapping = 0;
  if (!spheres.empty()) {
    PairList list;
    list.build(x, r, 1.0, 0.0, domain);
    for (const auto& p : list.pairs()) {
      const double d = (x[p.j] - x[p.i]).norm();
      c.min_gap_ratio = std::min(c.min_gap_ratio, d / (r[p.i] + r[p.j]));
      if (d < r[p.i] + r[p.j]) ++overlapping;
    }
  }
  std::ostringstream msg;
  msg.precision(6);
  if (c.out_of_range > 0) {
    msg << c.out_of_range << " radii outside [min_radius, max_radius]";
  } else if (c.outside > 0) {
    msg << c.outside << " spheres not inside the cylinder";
  } else if (overlapping > 0) {
    msg << overlapping << " overlapping pairs (min d/(r_i + r_j) = " << c.min_gap_ratio << ")";
  } else if (std::abs(c.porosity - target_porosity) > porosity_tolerance) {
    msg << "reached porosity " << 100.0 * c.porosity << " %, target " << 100.0 * target_porosity
        << " % +- " << 100.0 * porosity_tolerance << " pp";
  }
  c.violation = msg.str();
  return c;
}

}  // namespace pelletdem::cylinder_packing
