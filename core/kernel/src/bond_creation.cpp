// SPDX-License-Identifier: MIT
#include "pelletdem/bond_creation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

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

double crm_for_coordination_number(const ParticleStore& p, double target_cn, double max_crm) {
  const auto wanted =
      static_cast<std::size_t>(std::llround(target_cn * static_cast<double>(p.size())));
  const std::vector<double> ratios = sorted_distance_ratios(p, max_crm);
  if (wanted == 0) throw std::invalid_argument("target coordination number gives zero bonds");
  if (wanted >= ratios.size()) {
    throw std::invalid_argument("target coordination number needs " + std::to_string(wanted) +
                                " bonds, more than the pairs within CRM " +
                                std::to_string(max_crm));
  }
  const double crm = 0.5 * (ratios[wanted - 1] + ratios[wanted]);
  if (crm < 1.0)
    throw std::invalid_argument("target coordination number needs CRM < 1 (spheres overlap)");
  if (ratios[wanted - 1] == ratios[wanted]) {
    throw std::invalid_argument(
        "target coordination number falls between equal distance ratios (ties)");
  }
  return crm;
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

namespace pelletdem {

std::vector<std::pair<Index, Index>> pairs_of_ids(
    const ParticleStore& particles,
    const std::vector<std::pair<std::uint64_t, std::uint64_t>>& ids) {
  std::unordered_map<std::uint64_t, Index> index_of;
  index_of.reserve(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i)
    index_of.emplace(particles.id[i], static_cast<Index>(i));
  const auto index = [&](std::uint64_t id) {
    const auto it = index_of.find(id);
    if (it == index_of.end())
      throw std::invalid_argument("the bond list names particle id " + std::to_string(id) +
                                  ", which no particle has");
    return it->second;
  };
  std::vector<std::pair<Index, Index>> pairs;
  pairs.reserve(ids.size());
  for (const auto& [a, b] : ids) {
    const Index i = index(a), j = index(b);
    if (i == j)
      throw std::invalid_argument("the bond list bonds particle " + std::to_string(a) +
                                  " to itself");
    pairs.emplace_back(std::min(i, j), std::max(i, j));
  }
  std::sort(pairs.begin(), pairs.end());
  const auto twice = std::adjacent_find(pairs.begin(), pairs.end());
  if (twice != pairs.end())
    throw std::invalid_argument("the bond list bonds particles " +
                                std::to_string(particles.id[twice->first]) + " and " +
                                std::to_string(particles.id[twice->second]) + " twice");
  return pairs;
}

}  // namespace pelletdem
