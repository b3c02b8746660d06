// SPDX-License-Identifier: MIT
#include "pelletdem/pellet_copies.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"
#include "pelletdem/random.hpp"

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
  std::array<std::uint64_t, 3> per_axis{};
  for (int a = 0; a < 3; ++a)
    per_axis[static_cast<std::size_t>(a)] =
        extent[a] >= slot ? static_cast<std::uint64_t>(std::floor(extent[a] / slot)) : 0;
  const std::uint64_t slots = per_axis[0] * per_axis[1] * per_axis[2];
  if (slots < copies.count)
    throw InputError("/particles/copies/count",
                     std::to_string(copies.count) + " copies do not fit: the region holds " +
                         std::to_string(slots) + " slots of " + format_number(slot) +
                         " m (twice the pellet's reach plus four largest radii)");
  std::vector<std::uint64_t> order(slots);
  std::iota(order.begin(), order.end(), std::uint64_t{0});
  Rng rng(copies.seed);
  for (std::size_t k = order.size(); k > 1; --k) {  // Fisher-Yates, seeded
    const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(k));
    std::swap(order[k - 1], order[std::min(j, k - 1)]);
  }
  const std::uint64_t id_stride = *std::max_element(ids.begin(), ids.end()) + 1;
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

}  // namespace pelletdem
