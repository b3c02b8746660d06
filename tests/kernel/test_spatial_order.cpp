// SPDX-License-Identifier: MIT
// Spatial (Morton) storage order of generated and file packings: ids keep the generator's
// order, every sphere keeps its data, and a bonded compression gives the same loads either way
// (up to rounding, since only the summation order changes).
#include <catch2/catch.hpp>
#include <pelletdem/spatial_order.hpp>

#include "test_support.hpp"

using namespace pelletdem;

namespace {

/// A jittered 4×4×8 lattice from the generator, bonded at CRM 1.2 (no breakage), between
/// uniaxial plates closing at 50 mm/s.
nlohmann::json generated_block(bool spatial) {
  auto doc = test::bonded_scenario(nlohmann::json::array(), 1.2, {{"breakage", false}});
  doc["particles"].erase("inline");
  doc["particles"]["generator"] = {
      {"model", "lattice"},
      {"params",
       {{"counts", {4, 4, 8}}, {"radius", 0.2e-3}, {"spacing", 0.42e-3}, {"jitter", 5e-6}}}};
  doc["particles"]["spatial_order"] = spatial;
  test::add_steel_plates(doc);
  doc["protocol"] = {{"type", "uniaxial"},
                     {"plate_material", "steel"},
                     {"closing_speed", 0.05},
                     {"pellet_diameter", 2e-3}};
  return doc;
}

}  // namespace

TEST_CASE("spatial_order is a deterministic Morton permutation", "[particles][order]") {
  // Eight points at the corners of two cells per axis, given in reverse Morton order.
  std::vector<Vec3> x;
  for (int k = 7; k >= 0; --k) x.emplace_back(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  const auto order = spatial_order(x, 1.0);
  REQUIRE(order.size() == 8);
  for (std::size_t k = 0; k < 8; ++k) CHECK(order[k] == 7 - k);
  // Equal keys keep the input order.
  const auto same = spatial_order(std::vector<Vec3>(5, Vec3(0.1, 0.2, 0.3)), 1.0);
  for (std::size_t k = 0; k < 5; ++k) CHECK(same[k] == k);
}

TEST_CASE("Generated spheres are stored in spatial order with their generator ids",
          "[particles][order]") {
  auto plain = test::build(generated_block(false));
  auto sorted = test::build(generated_block(true));
  const std::size_t n = plain->particles.size();
  REQUIRE(n == 128);
  REQUIRE(sorted->particles.size() == n);
  bool reordered = false;
  for (std::size_t k = 0; k < n; ++k) {
    const auto id = sorted->particles.id[k];
    REQUIRE(id < n);
    CHECK(plain->particles.id[id] == id);
    CHECK(sorted->particles.position[k] == plain->particles.position[id]);
    CHECK(sorted->particles.radius[k] == plain->particles.radius[id]);
    reordered = reordered || id != k;
  }
  CHECK(reordered);
  CHECK(sorted->bonds.size() == plain->bonds.size());

  // Same loads on the plates after 2000 steps of compression, to rounding.
  for (int s = 0; s < 2000; ++s) {
    plain->step();
    sorted->step();
  }
  const double f_plain = plain->geometry[0].reaction_force.norm();
  const double f_sorted = sorted->geometry[0].reaction_force.norm();
  REQUIRE(f_plain > 0.0);
  CHECK(f_sorted == Approx(f_plain).epsilon(1e-9));
  CHECK(sorted->bond_energy() == Approx(plain->bond_energy()).epsilon(1e-9));
}
