// SPDX-License-Identifier: MIT
// Plane contacts from candidate lists (pelletdem/plate_detection.hpp) are those Plane::detect
// appends, bit for bit and in the same order, step after step while particles and plates move
// and the candidates are reused between neighbour-list rebuilds; the candidates are exactly the
// particles within the margin.
#include <catch2/catch.hpp>
#include <pelletdem/neighbor_list.hpp>
#include <pelletdem/plate_detection.hpp>
#include <pelletdem/random.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::same_bits;

namespace {

bool same(const WallContactBatch& a, const WallContactBatch& b) {
  return a.particle == b.particle && a.wall == b.wall && same_bits(a.normal, b.normal) &&
         same_bits(a.overlap, b.overlap) && same_bits(a.wall_velocity, b.wall_velocity);
}

ParticleStore random_box(std::size_t n, std::uint64_t seed) {
  return test::random_spheres(n, seed, Vec3::Constant(0.01), 2e-4, 4e-4);
}

}  // namespace

TEST_CASE("The plate candidates are the particles within the margin, ascending",
          "[kernel][geometry]") {
  const ParticleStore p = random_box(5000, 3);
  const Plane plate{Vec3(0.0, 0.0, 0.002), Vec3(0.1, 0.0, 1.0).normalized(), Vec3::Zero()};
  const double margin = 1e-4;
  std::vector<Index> expected;  // by the distance to the plane, not by Plane::overlap
  for (Index i = 0; i < p.size(); ++i) {
    const double height = (p.position[i] - plate.point).dot(plate.normal);
    if (height < p.radius[i] + margin) expected.push_back(i);
  }
  const std::vector<Index> found = plate_candidates(p, plate, margin);
  REQUIRE(found.size() > 500);
  REQUIRE(found.size() < p.size() / 2);
  CHECK(found == expected);
}

TEST_CASE("Plate contacts from candidates equal Plane::detect while particles and plates move",
          "[kernel][geometry]") {
  ParticleStore p = random_box(3000, 11);
  NeighborList list;
  const double skin = 2e-5;
  list.set_skin(skin);
  list.rebuild(p, {});
  // Two plates that close in on the box at 1 m/s per step of 1 µs (1 µm a step), a third that
  // stands still; particles jiggle by up to 3 µm a step, so the list rebuilds now and then.
  std::vector<Plane> planes{
      {Vec3(0.0, 0.0, 0.002), Vec3(0.0, 0.0, 1.0), Vec3(0.0, 0.0, 1.0)},
      {Vec3(0.0, 0.0, 0.008), Vec3(0.05, 0.0, -1.0).normalized(), Vec3(0.0, 0.0, -1.0)},
      {Vec3(0.004, 0.0, 0.0), Vec3(1.0, 0.0, 0.0), Vec3::Zero()}};
  std::vector<PlateCandidates> candidates(planes.size());
  Rng rng(5);
  std::size_t contacts = 0;
  for (int step = 0; step < 200; ++step) {
    for (auto& x : p.position)
      x += Vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)) * 1.5e-6;
    for (auto& plane : planes) plane.advance(1e-6);
    if (list.needs_rebuild(p)) list.rebuild(p, {});
    WallContactBatch expected, batch;
    for (std::size_t q = 0; q < planes.size(); ++q) {
      planes[q].detect(p, static_cast<Index>(q), expected);
      candidates[q].detect(p, planes[q], static_cast<Index>(q), skin, list.rebuild_count(), batch);
    }
    INFO("step " << step);
    REQUIRE(same(batch, expected));
    contacts += batch.size();
  }
  CHECK(contacts > 200 * 300);  // every step has many contacts
  CHECK(list.rebuild_count() > 5);
  for (const auto& c : candidates) {
    CHECK(c.searches() > 5);    // found again at rebuilds and as the plates moved
    CHECK(c.searches() < 150);  // and reused between
    CHECK(c.size() < p.size() / 2);
  }
}
