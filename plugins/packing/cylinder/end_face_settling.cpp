// SPDX-License-Identifier: MIT
// End-face settling (docs/theory.md §5.3 step 4, A23): a one-pass axial "deposition" of each
// end layer onto its plate. The spheres of the layer are visited from the plate
// outwards; sphere i drops along the axis to the highest of (a) its contact height
// with the plate, z = r_i, and (b) its contact height z_j + sqrt(S² - ℓ²) on every
// already visited sphere j at lateral distance ℓ < S = (r_i + r_j)(1 + 2·margin).
// Moving towards the plate only increases the distance to the unvisited spheres,
// which all lie farther from the plate, so no overlap can appear.
#include "end_face_settling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace pelletdem::cylinder_packing {
namespace {

/// Settles the layer next to z = 0 of the axially mirrored/unmirrored coordinates `h`
/// (distance of the centre from the plate). Returns the number of spheres moved.
std::size_t settle_layer(const std::vector<Vec3>& x, std::vector<double>& h,
                         const std::vector<double>& r, double plate_margin,
                         const CylinderDomain& domain, double depth) {
  std::vector<std::uint32_t> layer;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (h[k] <= depth) layer.push_back(static_cast<std::uint32_t>(k));
  }
  std::stable_sort(layer.begin(), layer.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return h[a] < h[b]; });
  if (layer.empty()) return 0;
  const double r_max = *std::max_element(r.begin(), r.end());
  // 2-D bins over the cross-section, edge >= the largest lateral reach 2·r_max.
  const double reach = 2.0 * r_max * (1.0 + 4.0 * kPairMargin);
  const int dim = std::max(1, static_cast<int>(std::floor(2.0 * domain.radius / reach)));
  const double inv = dim / (2.0 * domain.radius);
  auto bin = [&](double v) {
    return std::min(dim - 1, std::max(0, static_cast<int>(std::floor((v + domain.radius) * inv))));
  };
  std::vector<std::vector<std::uint32_t>> visited(static_cast<std::size_t>(dim) * dim);
  std::size_t moved = 0;
  for (const std::uint32_t i : layer) {
    const int bx = bin(x[i].x());
    const int by = bin(x[i].y());
    double target = r[i] + plate_margin;
    for (int cy = std::max(0, by - 1); cy <= std::min(dim - 1, by + 1); ++cy) {
      for (int cx = std::max(0, bx - 1); cx <= std::min(dim - 1, bx + 1); ++cx) {
        for (const std::uint32_t j : visited[static_cast<std::size_t>(cy) * dim + cx]) {
          const double s = (r[i] + r[j]) * (1.0 + 2.0 * kPairMargin);
          const double dx = x[j].x() - x[i].x();
          const double dy = x[j].y() - x[i].y();
          const double lateral2 = dx * dx + dy * dy;
          if (lateral2 >= s * s) continue;
          target = std::max(target, h[j] + std::sqrt(s * s - lateral2));
        }
      }
    }
    if (target < h[i]) {
      h[i] = target;
      ++moved;
    }
    visited[static_cast<std::size_t>(by) * dim + bx].push_back(i);
  }
  return moved;
}

}  // namespace

std::size_t settle_end_faces(std::vector<Vec3>& x, const std::vector<double>& r,
                             const CylinderDomain& domain, double depth) {
  const double margin = kWallMargin * domain.length;
  std::vector<double> h(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) h[k] = x[k].z();
  std::size_t moved = settle_layer(x, h, r, margin, domain, depth);
  for (std::size_t k = 0; k < x.size(); ++k) x[k].z() = h[k];
  for (std::size_t k = 0; k < x.size(); ++k) h[k] = domain.length - x[k].z();
  moved += settle_layer(x, h, r, margin, domain, depth);
  for (std::size_t k = 0; k < x.size(); ++k) x[k].z() = domain.length - h[k];
  return moved;
}

}  // namespace pelletdem::cylinder_packing
