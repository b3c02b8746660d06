// SPDX-License-Identifier: MIT
// Plane contacts from candidate lists (pelletdem/plate_detection.hpp) are those Plane::detect
// appends, bit for bit and in the same order, step after step while particles and plates move
// and the candidates are reused between neighbour-list rebuilds; the candidate search gives the
// same list on any thread count.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <pelletdem/neighbor_list.hpp>
#include <pelletdem/plate_detection.hpp>
#include <pelletdem/random.hpp>

#include "test_support.hpp"

using namespace pelletdem;

namespace {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool same(const WallContactBatch& a, const WallContactBatch& b) {
  return a.particle == b.particle && a.wall == b.wall && same_bits(a.normal, b.normal) &&
         same_bits(a.overlap, b.overlap) && same_bits(a.wall_velocity, b.wall_velocity);
}

ParticleStore random_box(std::size_t n, std::uint64_t seed) {
  return test::random_spheres(n, seed, Vec3::Constant(0.01), 2e-4, 4e-4);
}

}  // namespace

TEST_CASE("The plate candidate search is the same on any thread count", "[kernel][geometry]") {
  const ParticleStore p = random_box(5000, 3);  // several chunks of 1 024 and a partial one
  const Plane plate{Vec3(0.0, 0.0, 0.002), Vec3(0.1, 0.0, 1.0).normalized(), Vec3::Zero()};
  omp_set_num_threads(1);
  const std::vector<Index> serial = plate_candidates(p, plate, 1e-4);
  REQUIRE(serial.size() > 500);
  for (std::size_t k = 0; k < serial.size(); ++k) {
    const double delta =
        p.radius[serial[k]] - (p.position[serial[k]] - plate.point).dot(plate.normal);
    REQUIRE(delta > -1e-4);
  }
  for (const int threads : {2, 3}) {
    omp_set_num_threads(threads);
    CHECK(plate_candidates(p, plate, 1e-4) == serial);
  }
  omp_set_num_threads(1);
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
  std::vector<std::uint8_t> removed(p.size(), 0);
  for (std::size_t i = 0; i < removed.size(); i += 13) removed[i] = 1;
  Rng rng(5);
  std::size_t contacts = 0;
  for (int step = 0; step < 200; ++step) {
    for (auto& x : p.position)
      x += Vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)) * 1.5e-6;
    for (auto& plane : planes) plane.advance(1e-6);
    if (list.needs_rebuild(p)) list.rebuild(p, {});
    const auto& skip = step % 2 == 0 ? removed : std::vector<std::uint8_t>{};
    WallContactBatch expected, batch;
    for (std::size_t q = 0; q < planes.size(); ++q) {
      planes[q].detect(p, static_cast<Index>(q), expected);
      candidates[q].detect(p, planes[q], static_cast<Index>(q), skin, list.rebuild_count(), skip,
                           batch);
    }
    if (!skip.empty()) expected.drop_particles(skip);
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
