// SPDX-License-Identifier: MIT
#include "pelletdem/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace pelletdem {
namespace {

/// Spreads the low 21 bits of v so that two zero bits separate each (for 3-D interleaving).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::vector<std::size_t> spatial_order(const std::vector<Vec3>& positions, double cell) {
  std::vector<std::size_t> order(positions.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (positions.empty() || !(cell > 0.0)) return order;
  Vec3 low = positions.front();
  for (const Vec3& x : positions) low = low.cwiseMin(x);
  std::vector<std::uint64_t> key(positions.size());
  for (std::size_t k = 0; k < positions.size(); ++k) {
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor((positions[k][a] - low[a]) / cell);
      code |= spread_bits(static_cast<std::uint64_t>(std::clamp(c, 0.0, 2097151.0))) << a;
    }
    key[k] = code;
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  return order;
}

}  // namespace pelletdem
