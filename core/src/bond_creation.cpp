// SPDX-License-Identifier: MIT
#include "pelletdem/bond_creation.hpp"

#include <algorithm>
#include <cmath>

#include "pelletdem/neighbor_list.hpp"

namespace pelletdem {
namespace {

/// Candidate pairs within ratio·(r_i + r_j): a neighbour build with skin (ratio − 1)·2·r_max.
NeighborList candidates(const ParticleStore& p, double ratio) {
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  NeighborList list;
  list.set_skin(std::max(0.0, ratio - 1.0) * 2.0 * r_max * (1.0 + 1e-12));
  list.rebuild(p, {});
  return list;
}

}  // namespace

std::vector<std::pair<Index, Index>> find_bond_pairs(const ParticleStore& p, double crm) {
  const NeighborList list = candidates(p, crm);
  std::vector<std::pair<Index, Index>> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Index i = list.first[k], j = list.second[k];
    const double reach = crm * (p.radius[i] + p.radius[j]);
    if ((p.position[j] - p.position[i]).squaredNorm() < reach * reach) out.emplace_back(i, j);
  }
  return out;
}

std::vector<double> sorted_distance_ratios(const ParticleStore& p, double max_ratio) {
  const NeighborList list = candidates(p, max_ratio);
  std::vector<double> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Index i = list.first[k], j = list.second[k];
    const double ratio = (p.position[j] - p.position[i]).norm() / (p.radius[i] + p.radius[j]);
    if (ratio < max_ratio) out.push_back(ratio);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace pelletdem
