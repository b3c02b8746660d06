// SPDX-License-Identifier: MIT
#include "pelletdem/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pelletdem {

bool NeighborList::needs_rebuild(const ParticleStore& p) const {
  if (stale(p)) return true;
  const double limit2 = rebuild_distance2();
  const auto n = static_cast<std::ptrdiff_t>(p.size());
  // Every step scans all particles (a rebuild is rare), so the scan runs over the threads.
  // Branch-free (no early exit), so the scan vectorises.
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(| : moved) if (n > 2048)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    moved |= static_cast<int>((p.position[i] - reference_position_[i]).squaredNorm() > limit2);
  }
  return moved != 0;
}

void NeighborList::rebuild(const ParticleStore& p, const std::vector<std::uint64_t>& excluded) {
  const std::size_t n = p.size();
  std::vector<Index> new_first;
  std::vector<Index> new_second;
  new_first.reserve(first.size() + 16);
  new_second.reserve(second.size() + 16);

  if (n > 1) {
    Vec3 lo = p.position[0];
    Vec3 hi = p.position[0];
    double r_max = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      lo = lo.cwiseMin(p.position[i]);
      hi = hi.cwiseMax(p.position[i]);
      r_max = std::max(r_max, p.radius[i]);
    }
    // Cells at least as wide as the largest interaction range; capped in number so a
    // sparse, spread-out system does not allocate a huge grid.
    double cell = 2.0 * r_max + skin_;
    const Vec3 extent = (hi - lo).cwiseMax(1e-300);
    const double max_cells = 8.0 * static_cast<double>(n) + 64.0;
    while ((extent / cell).array().floor().cwiseMax(1.0).prod() > max_cells) cell *= 1.5;
    std::array<std::int64_t, 3> dims{};
    for (int a = 0; a < 3; ++a) {
      dims[static_cast<std::size_t>(a)] =
          std::max<std::int64_t>(1, static_cast<std::int64_t>(extent[a] / cell));
    }
    const auto cell_coord = [&](const Vec3& x, int a) {
      const auto c = static_cast<std::int64_t>((x[a] - lo[a]) / cell);
      return std::clamp<std::int64_t>(c, 0, dims[static_cast<std::size_t>(a)] - 1);
    };
    const std::int64_t total = dims[0] * dims[1] * dims[2];
    std::vector<std::int64_t> cell_of(n);
    std::vector<std::size_t> start(static_cast<std::size_t>(total) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& x = p.position[i];
      cell_of[i] = (cell_coord(x, 2) * dims[1] + cell_coord(x, 1)) * dims[0] + cell_coord(x, 0);
      ++start[static_cast<std::size_t>(cell_of[i]) + 1];
    }
    for (std::size_t c = 0; c < static_cast<std::size_t>(total); ++c) start[c + 1] += start[c];
    std::vector<Index> members(n);
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      members[fill[static_cast<std::size_t>(cell_of[i])]++] = static_cast<Index>(i);

    std::vector<Index> candidates;
    for (std::size_t i = 0; i < n; ++i) {
      candidates.clear();
      const Vec3& xi = p.position[i];
      const std::int64_t cx = cell_coord(xi, 0), cy = cell_coord(xi, 1), cz = cell_coord(xi, 2);
      for (std::int64_t z = std::max<std::int64_t>(0, cz - 1); z <= std::min(dims[2] - 1, cz + 1);
           ++z) {
        for (std::int64_t y = std::max<std::int64_t>(0, cy - 1); y <= std::min(dims[1] - 1, cy + 1);
             ++y) {
          for (std::int64_t x = std::max<std::int64_t>(0, cx - 1);
               x <= std::min(dims[0] - 1, cx + 1); ++x) {
            const auto c = static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x);
            for (std::size_t k = start[c]; k < start[c + 1]; ++k) {
              const Index j = members[k];
              if (j <= i) continue;
              const double range = p.radius[i] + p.radius[j] + skin_;
              if ((p.position[j] - xi).squaredNorm() < range * range) candidates.push_back(j);
            }
          }
        }
      }
      std::sort(candidates.begin(), candidates.end());
      for (Index j : candidates) {
        if (!excluded.empty() &&
            std::binary_search(excluded.begin(), excluded.end(), key(static_cast<Index>(i), j))) {
          continue;
        }
        new_first.push_back(static_cast<Index>(i));
        new_second.push_back(j);
      }
    }
  }

  // Carry history over: both lists are sorted by key, so a merge finds every surviving pair.
  std::vector<Vec3> new_spring(new_first.size(), Vec3::Zero());
  std::vector<Vec3> new_rolling(new_first.size(), Vec3::Zero());
  std::size_t old_k = 0;
  for (std::size_t k = 0; k < new_first.size(); ++k) {
    const std::uint64_t target = key(new_first[k], new_second[k]);
    while (old_k < first.size() && key(first[old_k], second[old_k]) < target) ++old_k;
    if (old_k < first.size() && key(first[old_k], second[old_k]) == target) {
      new_spring[k] = tangential_spring[old_k];
      new_rolling[k] = rolling_spring[old_k];
    }
  }
  first = std::move(new_first);
  second = std::move(new_second);
  tangential_spring = std::move(new_spring);
  rolling_spring = std::move(new_rolling);
  reference_position_ = p.position;
  ++rebuilds_;
  index_particles(n);
}

void NeighborList::insert(std::vector<std::uint64_t> keys) {
  if (reference_position_.empty()) return;  // a rebuild comes first
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  const std::size_t old_size = first.size();
  std::vector<Index> new_first, new_second;
  std::vector<Vec3> new_spring, new_rolling;
  new_first.reserve(old_size + keys.size());
  new_second.reserve(old_size + keys.size());
  new_spring.reserve(old_size + keys.size());
  new_rolling.reserve(old_size + keys.size());
  const auto append = [&](Index i, Index j, const Vec3& spring, const Vec3& rolling) {
    new_first.push_back(i);
    new_second.push_back(j);
    new_spring.push_back(spring);
    new_rolling.push_back(rolling);
  };
  std::size_t k = 0;
  const auto keep_below = [&](std::uint64_t limit) {  // the old pairs up to key `limit`
    for (; k < old_size && key(first[k], second[k]) < limit; ++k)
      append(first[k], second[k], tangential_spring[k], rolling_spring[k]);
  };
  for (const std::uint64_t add : keys) {
    keep_below(add);
    if (k < old_size && key(first[k], second[k]) == add) continue;  // already listed
    append(static_cast<Index>(add >> 32), static_cast<Index>(add & 0xffffffffu), Vec3::Zero(),
           Vec3::Zero());
  }
  keep_below(std::numeric_limits<std::uint64_t>::max());  // the rest (no pair i < j has it)
  first = std::move(new_first);
  second = std::move(new_second);
  tangential_spring = std::move(new_spring);
  rolling_spring = std::move(new_rolling);
  index_particles(first_offset.empty() ? 0 : first_offset.size() - 1);
}

void NeighborList::index_particles(std::size_t particles) {
  const std::size_t pairs = first.size();
  for (std::size_t k = 0; k < pairs; ++k) {
    if (!(first[k] < second[k] && second[k] < particles) ||
        (k > 0 && key(first[k - 1], second[k - 1]) >= key(first[k], second[k])))
      throw StateFormatError("the neighbour list is not sorted pairs i < j of known particles");
  }
  first_offset.assign(particles + 1, 0);
  second_offset.assign(particles + 1, 0);
  for (std::size_t k = 0; k < pairs; ++k) {
    ++first_offset[first[k] + 1];
    ++second_offset[second[k] + 1];
  }
  for (std::size_t i = 0; i < particles; ++i) {
    first_offset[i + 1] += first_offset[i];
    second_offset[i + 1] += second_offset[i];
  }
  as_second.resize(pairs);
  std::vector<std::size_t> fill(second_offset.begin(), second_offset.end() - 1);
  for (std::size_t k = 0; k < pairs; ++k)
    as_second[fill[second[k]]++] = static_cast<std::uint32_t>(k);
}

void NeighborList::save_state(StateWriter& out) const {
  out.put(first);
  out.put(second);
  out.put(tangential_spring);
  out.put(rolling_spring);
  out.put(rebuilds_);
  out.put(reference_position_);
}

void NeighborList::restore_state(StateReader& in) {
  in.get(first);
  in.get(second);
  in.get(tangential_spring);
  in.get(rolling_spring);
  in.get(rebuilds_);
  in.get(reference_position_);
  if (second.size() != first.size() || tangential_spring.size() != first.size() ||
      rolling_spring.size() != first.size())
    throw StateFormatError("the neighbour list's columns differ in length");
}

}  // namespace pelletdem
