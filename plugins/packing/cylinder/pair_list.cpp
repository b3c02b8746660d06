// SPDX-License-Identifier: MIT
// Cell-grid construction of the Verlet pair list (counting sort into cubic cells
// of edge >= the largest cut-off, then a 27-cell search per sphere).
#include "pair_list.hpp"

#include <algorithm>
#include <cmath>

namespace pelletdem::cylinder_packing {

void PairList::build(const std::vector<Vec3>& x, const std::vector<double>& r, double scale,
                     double skin, const CylinderDomain& domain) {
  const std::size_t n = x.size();
  scale_ = scale;
  skin_ = skin;
  reference_ = x;
  pairs_.clear();
  if (n < 2) return;
  const double r_max = *std::max_element(r.begin(), r.end());
  const double cutoff = 2.0 * scale * r_max + skin;
  // Bounding box of the cylinder, padded by one cut-off (centres stay inside the cylinder).
  const double lo[3] = {-domain.radius, -domain.radius, 0.0};
  const double hi[3] = {domain.radius, domain.radius, domain.length};
  int dims[3];
  double inv_cell[3];
  for (int a = 0; a < 3; ++a) {
    const double extent = hi[a] - lo[a];
    dims[a] = std::max(1, std::min(1024, static_cast<int>(std::floor(extent / cutoff))));
    inv_cell[a] = dims[a] / extent;
  }
  const std::size_t n_cells = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  auto coord = [&](const Vec3& p, int a) {
    const int c = static_cast<int>(std::floor((p[a] - lo[a]) * inv_cell[a]));
    return std::min(dims[a] - 1, std::max(0, c));
  };
  cell_of_.resize(n);
  cell_start_.assign(n_cells + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t c =
        (static_cast<std::size_t>(coord(x[k], 2)) * dims[1] + coord(x[k], 1)) * dims[0] +
        coord(x[k], 0);
    cell_of_[k] = static_cast<std::uint32_t>(c);
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      cell_items_[fill[cell_of_[k]]++] = static_cast<std::uint32_t>(k);
  }
  std::vector<std::uint32_t> found;
  for (std::size_t i = 0; i < n; ++i) {
    const int ci[3] = {coord(x[i], 0), coord(x[i], 1), coord(x[i], 2)};
    found.clear();
    for (int dz = -1; dz <= 1; ++dz) {
      const int cz = ci[2] + dz;
      if (cz < 0 || cz >= dims[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int cy = ci[1] + dy;
        if (cy < 0 || cy >= dims[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int cx = ci[0] + dx;
          if (cx < 0 || cx >= dims[0]) continue;
          const std::size_t c = (static_cast<std::size_t>(cz) * dims[1] + cy) * dims[0] + cx;
          for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const std::uint32_t j = cell_items_[k];
            if (j <= i) continue;
            const double reach = scale * (r[i] + r[j]) + skin;
            if ((x[j] - x[i]).squaredNorm() < reach * reach) found.push_back(j);
          }
        }
      }
    }
    std::sort(found.begin(), found.end());
    for (const std::uint32_t j : found) pairs_.push_back(Pair{static_cast<std::uint32_t>(i), j});
  }
}

bool PairList::stale(const std::vector<Vec3>& x) const {
  if (reference_.size() != x.size()) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if ((x[k] - reference_[k]).squaredNorm() > limit2) return true;
  }
  return false;
}

}  // namespace pelletdem::cylinder_packing
