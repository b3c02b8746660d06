// SPDX-License-Identifier: MIT
// Poisson-disk sampling by Bridson's algorithm (R. Bridson, "Fast Poisson disk
// sampling in arbitrary dimensions", SIGGRAPH 2007 sketches): a background grid of
// cell edge h/sqrt(3) holds at most one node per cell; an active node spawns up to k
// candidates uniform in the shell [h, 2h] around it, each accepted if it lies in the
// region and no node is closer than h; a node with k rejections retires. The end
// planes are sampled first in 2-D (annulus candidates within the plane), then the
// volume grows from all end-plane nodes, which makes the end faces flat (docs/theory.md §5.2).
#include "poisson_disk.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pelletdem::cylinder_packing {
namespace {

class NodeGrid {
 public:
  NodeGrid(double rho_max, double z_lo, double z_hi, double spacing)
      : rho_max_(rho_max), z_lo_(z_lo), z_hi_(z_hi), spacing_(spacing) {
    cell_ = spacing / std::sqrt(3.0);
    lo_ = Vec3(-rho_max, -rho_max, z_lo);
    const double ext[3] = {2.0 * rho_max, 2.0 * rho_max, z_hi - z_lo};
    for (int a = 0; a < 3; ++a)
      dims_[a] = std::max(1, static_cast<int>(std::ceil(ext[a] / cell_)) + 1);
    cells_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2], 0);
  }

  bool inside(const Vec3& p) const {
    return p.x() * p.x() + p.y() * p.y() <= rho_max_ * rho_max_ && p.z() >= z_lo_ && p.z() <= z_hi_;
  }

  /// True if p is in the region and at least `spacing` from every node.
  bool accepts(const Vec3& p) const {
    if (!inside(p)) return false;
    int c[3];
    cell_of(p, c);
    for (int dz = -2; dz <= 2; ++dz) {
      const int z = c[2] + dz;
      if (z < 0 || z >= dims_[2]) continue;
      for (int dy = -2; dy <= 2; ++dy) {
        const int y = c[1] + dy;
        if (y < 0 || y >= dims_[1]) continue;
        for (int dx = -2; dx <= 2; ++dx) {
          const int x = c[0] + dx;
          if (x < 0 || x >= dims_[0]) continue;
          const std::uint32_t k = cells_[index(x, y, z)];
          if (k != 0 && (nodes[k - 1] - p).squaredNorm() < spacing_ * spacing_) return false;
        }
      }
    }
    return true;
  }

  void add(const Vec3& p) {
    nodes.push_back(p);
    int c[3];
    cell_of(p, c);
    cells_[index(c[0], c[1], c[2])] = static_cast<std::uint32_t>(nodes.size());
  }

  std::vector<Vec3> nodes;

 private:
  void cell_of(const Vec3& p, int c[3]) const {
    for (int a = 0; a < 3; ++a) {
      c[a] = std::min(dims_[a] - 1,
                      std::max(0, static_cast<int>(std::floor((p[a] - lo_[a]) / cell_))));
    }
  }
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
  }

  double rho_max_, z_lo_, z_hi_, spacing_, cell_;
  Vec3 lo_;
  int dims_[3];
  std::vector<std::uint32_t> cells_;
};

std::size_t pick(std::size_t n, Rng& rng) {
  return std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)));
}

/// Bridson growth from the active nodes; `planar` keeps candidates in the plane of their parent.
void grow(NodeGrid& grid, std::vector<std::uint32_t> active, double spacing, int candidates,
          bool planar, Rng& rng) {
  while (!active.empty()) {
    const std::size_t slot = pick(active.size(), rng);
    const Vec3 base = grid.nodes[active[slot]];
    bool placed = false;
    for (int t = 0; t < candidates && !placed; ++t) {
      // Uniform in the shell (or annulus) of radii [h, 2h].
      Vec3 dir;
      double dist;
      if (planar) {
        const double phi = 2.0 * kPi * rng.uniform();
        dir = Vec3(std::cos(phi), std::sin(phi), 0.0);
        dist = spacing * std::sqrt(1.0 + 3.0 * rng.uniform());
      } else {
        const double cz = 2.0 * rng.uniform() - 1.0;
        const double phi = 2.0 * kPi * rng.uniform();
        const double sz = std::sqrt(std::max(0.0, 1.0 - cz * cz));
        dir = Vec3(sz * std::cos(phi), sz * std::sin(phi), cz);
        dist = spacing * std::cbrt(1.0 + 7.0 * rng.uniform());
      }
      const Vec3 p = base + dist * dir;
      if (grid.accepts(p)) {
        grid.add(p);
        active.push_back(static_cast<std::uint32_t>(grid.nodes.size() - 1));
        placed = true;
      }
    }
    if (!placed) {
      active[slot] = active.back();
      active.pop_back();
    }
  }
}

}  // namespace

std::vector<Vec3> poisson_disk_nodes(double rho_max, double z_lo, double z_hi, double spacing,
                                     int candidates, Rng& rng) {
  NodeGrid grid(rho_max, z_lo, z_hi, spacing);
  for (const double z : {z_lo, z_hi}) {
    const std::size_t first = grid.nodes.size();
    const double rho = rho_max * std::sqrt(rng.uniform());
    const double phi = 2.0 * kPi * rng.uniform();
    const Vec3 seed(rho * std::cos(phi), rho * std::sin(phi), z);
    if (!grid.accepts(seed)) continue;
    grid.add(seed);
    grow(grid, {static_cast<std::uint32_t>(first)}, spacing, candidates, true, rng);
  }
  std::vector<std::uint32_t> active(grid.nodes.size());
  for (std::size_t k = 0; k < active.size(); ++k) active[k] = static_cast<std::uint32_t>(k);
  if (active.empty()) {
    grid.add(Vec3(0.0, 0.0, 0.5 * (z_lo + z_hi)));
    active.push_back(0);
  }
  grow(grid, active, spacing, candidates, false, rng);
  return std::move(grid.nodes);
}

}  // namespace pelletdem::cylinder_packing
