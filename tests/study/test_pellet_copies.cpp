// SPDX-License-Identifier: MIT
// Beds of pellets (pellet_copies.hpp): each copy is its pellet turned rigidly, copies stay apart
// by more than any bond reaches, rotations are uniform, the seed decides everything, and a
// region too small is refused naming the count; in a scenario the copies bond inside themselves
// only.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <pelletdem/error.hpp>
#include <pelletdem/pellet_copies.hpp>
#include <pelletdem/spatial_order.hpp>
#include <set>

#include "test_support.hpp"

using pelletdem::PelletCopies;
using pelletdem::Sphere;
using pelletdem::Vec3;

namespace {

const std::vector<Sphere> kPellet = {{Vec3(0, 0, 0), 1e-3},
                                     {Vec3(1.9e-3, 0, 0), 1e-3},
                                     {Vec3(0, 2e-3, 0.5e-3), 0.8e-3},
                                     {Vec3(1e-3, 1e-3, 1.8e-3), 0.9e-3}};

PelletCopies box(std::uint64_t count, double side, std::uint64_t seed = 7) {
  return {count, Vec3::Zero(), Vec3::Constant(side), seed};
}

}  // namespace

TEST_CASE("each copy is its pellet turned rigidly, and copies stay apart", "[copies]") {
  std::vector<std::uint64_t> ids;
  const auto bed = pelletdem::copy_pellets(kPellet, ids, box(27, 0.05));
  REQUIRE(bed.size() == 27 * kPellet.size());
  const std::size_t n = kPellet.size();
  for (std::size_t k = 0; k < 27; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      CHECK(ids[k * n + i] == k * n + i);  // stride max id + 1 = n
      CHECK(bed[k * n + i].radius == kPellet[i].radius);
      for (std::size_t j = i + 1; j < n; ++j) {
        const double d0 = (kPellet[i].position - kPellet[j].position).norm();
        const double d = (bed[k * n + i].position - bed[k * n + j].position).norm();
        CHECK(std::abs(d - d0) < 1e-15);
      }
    }
  }
  double closest = 1.0;  // the smallest surface gap between spheres of different copies
  for (std::size_t a = 0; a < bed.size(); ++a)
    for (std::size_t b = a + 1; b < bed.size(); ++b)
      if (a / n != b / n)
        closest = std::min(
            closest, (bed[a].position - bed[b].position).norm() - bed[a].radius - bed[b].radius);
  CHECK(closest >= 4.0 * 1e-3 * (1.0 - 1e-12));  // four largest radii
}

TEST_CASE("a bed is stored pellet by pellet, not in one whole-bed Morton order", "[copies]") {
  // A rod of 12 spheres, like a pellet many cells long: whole-bed Morton cells cut through it.
  std::vector<Sphere> rod;
  for (int i = 0; i < 12; ++i) rod.push_back({Vec3(1.9e-3 * i, 0, 0), 1e-3});
  std::vector<std::uint64_t> ids;
  const auto bed = pelletdem::copy_pellets(rod, ids, box(64, 0.12));
  const std::size_t n = rod.size();
  // How many memory blocks of n spheres hold more than one copy under an order.
  const auto mixed_blocks = [&](const std::vector<std::size_t>& order) {
    std::size_t mixed = 0;
    for (std::size_t b = 0; b < 64; ++b)
      for (std::size_t i = b * n + 1; i < (b + 1) * n; ++i)
        if (order[i] / n != order[b * n] / n) {
          ++mixed;
          break;
        }
    return mixed;
  };
  const std::vector<std::size_t> order = pelletdem::bed_order(rod, bed);
  REQUIRE(order.size() == bed.size());
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) REQUIRE(sorted[i] == i);  // a permutation
  CHECK(mixed_blocks(order) == 0);
  // The case discriminates: the whole bed in one Morton order splits copies.
  std::vector<Vec3> positions;
  for (const auto& s : bed) positions.push_back(s.position);
  CHECK(mixed_blocks(pelletdem::spatial_order(positions, 2e-3)) > 0);
}

TEST_CASE("copies are turned uniformly at random, by the seed alone", "[copies]") {
  const std::vector<Sphere> dumbbell = {{Vec3(-1e-3, 0, 0), 0.5e-3}, {Vec3(1e-3, 0, 0), 0.5e-3}};
  std::vector<std::uint64_t> ids;
  const auto bed = pelletdem::copy_pellets(dumbbell, ids, box(512, 0.1, 3));
  Vec3 mean = Vec3::Zero();
  double z2 = 0.0;
  for (std::size_t k = 0; k < 512; ++k) {
    const Vec3 axis = (bed[2 * k + 1].position - bed[2 * k].position).normalized();
    mean += axis / 512.0;
    z2 += axis.z() * axis.z() / 512.0;
  }
  // Uniform axes: each component of the mean has sd 1/sqrt(3·512) = 0.026; <z²> = 1/3 with sd
  // sqrt((1/5 − 1/9)/512) = 0.013. Bounds at about 4.5 sd.
  CHECK(mean.norm() < 0.2);
  CHECK(std::abs(z2 - 1.0 / 3.0) < 0.06);
  std::vector<std::uint64_t> again_ids, other_ids;
  const auto again = pelletdem::copy_pellets(dumbbell, again_ids, box(512, 0.1, 3));
  const auto other = pelletdem::copy_pellets(dumbbell, other_ids, box(512, 0.1, 4));
  CHECK(again[777].position == bed[777].position);
  CHECK(other[777].position != bed[777].position);
}

TEST_CASE("a region with fewer slots than copies is refused", "[copies]") {
  std::vector<std::uint64_t> ids;
  try {
    (void)pelletdem::copy_pellets(kPellet, ids, box(9, 0.02));
    FAIL("accepted");
  } catch (const pelletdem::InputError& e) {
    CHECK(e.pointer() == "/particles/copies/count");
    CHECK_THAT(e.rule(), Catch::Matchers::Contains("9 copies do not fit: the region holds 8"));
  }
}

TEST_CASE("/particles/copies: a bed of a generator's pellet, bonded inside each copy", "[copies]") {
  auto doc = pelletdem::test::bonded_scenario(nlohmann::json::array(), 1.2);
  doc["particles"].erase("inline");
  doc["particles"]["generator"] = {{"model", "cylinder_packing"},
                                   {"params",
                                    {{"count", 60},
                                     {"diameter", 0.002},
                                     {"length", 0.003},
                                     {"min_radius", 0.00022},
                                     {"max_radius", 0.00026},
                                     {"porosity", 0.55}}}};
  doc["particles"]["target_mass"] = 1e-5;
  auto one = pelletdem::test::build(doc);
  constexpr std::size_t kCopies = 20;  // of 32 slots
  doc["particles"]["copies"] = {
      {"count", kCopies}, {"min", {0, 0, 0}}, {"max", {0.02, 0.02, 0.01}}};
  auto bed = pelletdem::test::build(doc);
  REQUIRE(bed->particles.size() == kCopies * one->particles.size());
  CHECK(bed->bonds.size() == kCopies * one->bonds.size());  // none between copies
  double mass = 0.0;
  for (double m : bed->particles.mass) mass += m;
  CHECK(mass == Approx(kCopies * 1e-5).epsilon(1e-12));  // target_mass is each copy's
  // Memory order is pellet by pellet: each block of n spheres is one copy (id / n), each copy
  // once.
  const std::size_t n = one->particles.size();
  std::set<std::uint64_t> blocks;
  for (std::size_t c = 0; c < kCopies; ++c) {
    std::set<std::uint64_t> in_block;
    for (std::size_t i = c * n; i < (c + 1) * n; ++i) in_block.insert(bed->particles.id[i] / n);
    CHECK(in_block.size() == 1);
    blocks.insert(*in_block.begin());
  }
  CHECK(blocks.size() == kCopies);
  SECTION("a region too small is refused naming the count") {
    doc["particles"]["copies"]["count"] = 500;
    CHECK(pelletdem::test::input_error_pointer([&] { pelletdem::test::build(doc); }) ==
          "/particles/copies/count");
  }
  SECTION("inline spheres are not copied") {
    auto inline_doc = pelletdem::test::bonded_scenario(
        nlohmann::json::array({pelletdem::test::sphere(Vec3::Zero(), 1e-3)}), 1.2);
    inline_doc["particles"]["copies"] = doc["particles"]["copies"];
    CHECK(pelletdem::test::input_error_pointer([&] { pelletdem::test::build(inline_doc); }) ==
          "/particles/copies");
  }
}
