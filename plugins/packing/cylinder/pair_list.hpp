// SPDX-License-Identifier: MIT
#pragma once
/// Verlet pair list for spheres in the packing domain, built from a uniform cell
/// grid over the cylinder's bounding box. A pair (i < j) is listed when
/// d_ij < scale·(r_i + r_j) + skin; the list stays valid while no centre has moved
/// more than skin/2 since the build (and the scale is unchanged).
#include <cstdint>
#include <vector>

#include "cylinder_domain.hpp"

namespace pelletdem::cylinder_packing {

class PairList {
 public:
  struct Pair {
    std::uint32_t i;
    std::uint32_t j;
  };

  /// Lists every pair with d_ij < scale·(r_i + r_j) + skin, sorted by (i, j).
  void build(const std::vector<Vec3>& x, const std::vector<double>& r, double scale, double skin,
             const CylinderDomain& domain);
  /// True if some centre moved more than skin/2 since the last build.
  bool stale(const std::vector<Vec3>& x) const;

  const std::vector<Pair>& pairs() const { return pairs_; }
  double scale() const { return scale_; }

 private:
  std::vector<Pair> pairs_;
  std::vector<Vec3> reference_;
  double scale_ = 0.0;
  double skin_ = 0.0;
  // Cell grid scratch (kept to avoid reallocation).
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_items_;
  std::vector<std::uint32_t> cell_of_;
};

}  // namespace pelletdem::cylinder_packing
