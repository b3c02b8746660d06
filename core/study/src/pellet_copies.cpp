// SPDX-License-Identifier: MIT
#include "pelletdem/pellet_copies.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>

#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"
#include "pelletdem/random.hpp"
#include "pelletdem/spatial_order.hpp"

namespace pelletdem {
namespace {

/// A rotation drawn uniformly over SO(3) (Shoemake's method: a uniform unit quaternion).
Eigen::Matrix3d random_rotation(Rng& rng) {
  const double u1 = rng.uniform(), u2 = 2.0 * kPi * rng.uniform(), u3 = 2.0 * kPi * rng.uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const Eigen::Quaterniond q(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3),
                             b * std::cos(u3));
  return q.normalized().toRotationMatrix();
}

Vec3 centroid(const std::vector<Sphere>& pellet) {
  Vec3 c = Vec3::Zero();
  for (const Sphere& s : pellet) c += s.position / static_cast<double>(pellet.size());
  return c;
}

}  // namespace

double pellet_slot(const std::vector<Sphere>& pellet) {
  const Vec3 centre = centroid(pellet);
  double reach = 0.0, r_max = 0.0;
  for (const Sphere& s : pellet) {
    reach = std::max(reach, (s.position - centre).norm() + s.radius);
    r_max = std::max(r_max, s.radius);
  }
  return 2.0 * reach + 4.0 * r_max;
}

std::vector<Sphere> copy_pellets(const std::vector<Sphere>& pellet, std::vector<std::uint64_t>& ids,
                                 const PelletCopies& copies) {
  const std::size_t n = pellet.size();
  if (n == 0) return {};
  if (ids.empty()) {
    ids.resize(n);
    std::iota(ids.begin(), ids.end(), std::uint64_t{0});
  }
  const Vec3 centre = centroid(pellet);
  // Cubic slots: any rotation fits in its slot, and two copies' spheres stay more than 4 r_max
  // apart (no bond at any CRM ≤ 3).
  const double slot = pellet_slot(pellet);
  const Vec3 extent = copies.region_max - copies.region_min;
  // Slots per axis, capped (a box of 2^20 slots a side is more than any bed); counted in double
  // so their product cannot wrap.
  std::array<std::uint64_t, 3> per_axis{};
  double slots_d = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double fit = extent[a] >= slot ? std::min(std::floor(extent[a] / slot), 1048576.0) : 0.0;
    per_axis[static_cast<std::size_t>(a)] = static_cast<std::uint64_t>(fit);
    slots_d *= fit;
  }
  const auto slots = static_cast<std::uint64_t>(slots_d);
  if (slots_d < static_cast<double>(copies.count))
    throw InputError("/particles/copies/count",
                     std::to_string(copies.count) + " copies do not fit: the region holds " +
                         std::to_string(slots) + " slots of " + format_number(slot) +
                         " m (twice the pellet's reach plus four largest radii)");
  Rng rng(copies.seed);
  std::vector<std::uint64_t> order;  // the slots the copies take, in copy order
  if (slots <= 4 * copies.count) {   // a seeded Fisher-Yates shuffle of every slot
    order.resize(slots);
    std::iota(order.begin(), order.end(), std::uint64_t{0});
    for (std::size_t k = order.size(); k > 1; --k) {
      const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(k));
      std::swap(order[k - 1], order[std::min(j, k - 1)]);
    }
  } else {  // many more slots than copies: distinct slots drawn by rejection
    std::set<std::uint64_t> taken;
    while (order.size() < copies.count) {
      const auto s = std::min(static_cast<std::uint64_t>(rng.uniform() * slots_d), slots - 1);
      if (taken.insert(s).second) order.push_back(s);
    }
  }
  const std::uint64_t max_id = *std::max_element(ids.begin(), ids.end());
  if (max_id >= std::numeric_limits<std::uint64_t>::max() / (copies.count + 1))
    throw InputError("/particles/copies/count",
                     "the copies' ids (copy · (largest id + 1) + id) would overflow 64 bits");
  const std::uint64_t id_stride = max_id + 1;
  std::vector<Sphere> out;
  std::vector<std::uint64_t> out_ids;
  out.reserve(n * copies.count);
  out_ids.reserve(n * copies.count);
  for (std::uint64_t k = 0; k < copies.count; ++k) {
    const std::uint64_t s = order[k];
    const Vec3 cell(static_cast<double>(s % per_axis[0]),
                    static_cast<double>((s / per_axis[0]) % per_axis[1]),
                    static_cast<double>(s / (per_axis[0] * per_axis[1])));
    const Vec3 at = copies.region_min + slot * (cell + Vec3::Constant(0.5));
    const Eigen::Matrix3d turn = random_rotation(rng);
    for (std::size_t j = 0; j < n; ++j) {
      out.push_back({at + turn * (pellet[j].position - centre), pellet[j].radius});
      out_ids.push_back(k * id_stride + ids[j]);
    }
  }
  ids = std::move(out_ids);
  return out;
}

std::vector<std::size_t> packing_order(const std::vector<Sphere>& spheres) {
  std::vector<Vec3> positions;
  positions.reserve(spheres.size());
  double r_max = 0.0;
  for (const auto& s : spheres) {
    positions.push_back(s.position);
    r_max = std::max(r_max, s.radius);
  }
  return spatial_order(positions, 2.0 * r_max);
}

std::vector<std::size_t> bed_order(const std::vector<Sphere>& pellet,
                                   const std::vector<Sphere>& bed) {
  const std::size_t n = pellet.size();
  if (n == 0 || bed.size() % n != 0)
    throw std::logic_error("bed_order: the bed is not whole copies of the pellet");
  const std::size_t count = bed.size() / n;
  const std::vector<std::size_t> within = packing_order(pellet);
  std::vector<Vec3> centres(count, Vec3::Zero());
  for (std::size_t k = 0; k < count; ++k) {
    for (std::size_t j = 0; j < n; ++j) centres[k] += bed[k * n + j].position;
    centres[k] /= static_cast<double>(n);
  }
  std::vector<std::size_t> order;
  order.reserve(bed.size());
  for (const std::size_t k : spatial_order(centres, pellet_slot(pellet)))
    for (const std::size_t j : within) order.push_back(k * n + j);
  return order;
}

}  // namespace pelletdem
