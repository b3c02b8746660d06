// SPDX-License-Identifier: MIT
// The kernel's plate detection over the threads (pelletdem/plate_detection.hpp) appends what
// Plane::detect appends for each plate in turn, bit for bit and in the same order, on any thread
// count, skipping removed particles as a drop afterwards would.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <pelletdem/plate_detection.hpp>
#include <pelletdem/random.hpp>

using namespace pelletdem;

namespace {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void require_same(const WallContactBatch& a, const WallContactBatch& b) {
  REQUIRE(a.size() == b.size());
  CHECK(a.particle == b.particle);
  CHECK(a.wall == b.wall);
  CHECK(same_bits(a.normal, b.normal));
  CHECK(same_bits(a.overlap, b.overlap));
  CHECK(same_bits(a.wall_velocity, b.wall_velocity));
}

}  // namespace

TEST_CASE("Plate detection over the threads equals Plane::detect plate by plate",
          "[kernel][geometry]") {
  // 5 000 spheres in a 10 mm box (several chunks of 1 024 and a partial one), three tilted,
  // moving planes that each cut part of the box, a wall before them that is not one of them.
  Rng rng(11);
  ParticleStore p;
  for (int i = 0; i < 5000; ++i) {
    ParticleInit init;
    init.position = Vec3(rng.uniform(0, 0.01), rng.uniform(0, 0.01), rng.uniform(0, 0.01));
    init.radius = rng.uniform(2e-4, 4e-4);
    p.add(init, 1000.0);
  }
  std::vector<Plane> planes(3);
  planes[0] = {Vec3(0.0, 0.0, 0.002), Vec3(0.1, 0.0, 1.0).normalized(), Vec3(0, 0, 0.01)};
  planes[1] = {Vec3(0.008, 0.0, 0.0), Vec3(-1.0, 0.2, 0.1).normalized(), Vec3(-0.01, 0, 0)};
  planes[2] = {Vec3(0.0, 0.005, 0.0), Vec3(0.0, 1.0, 0.0), Vec3::Zero()};
  const std::vector<const Plane*> run{&planes[0], &planes[1], &planes[2]};
  std::vector<std::uint8_t> removed(p.size(), 0);
  for (std::size_t i = 0; i < removed.size(); i += 7) removed[i] = 1;

  for (const bool skip : {false, true}) {
    WallContactBatch serial;
    serial.push(17, 0, Vec3::UnitX(), 1e-5, Vec3::Zero());  // an earlier wall's contact
    for (std::size_t q = 0; q < planes.size(); ++q)
      planes[q].detect(p, static_cast<Index>(q + 1), serial);
    if (skip) serial.drop_particles(removed);
    REQUIRE(serial.size() > 500);  // every plate touches many spheres
    for (const int threads : {1, 2, 3}) {
      INFO("skip " << skip << ", " << threads << " threads");
      omp_set_num_threads(threads);
      WallContactBatch batch;
      batch.push(17, 0, Vec3::UnitX(), 1e-5, Vec3::Zero());
      detect_plates(p, run, 1, skip ? removed : std::vector<std::uint8_t>{}, batch);
      require_same(batch, serial);
    }
  }
  omp_set_num_threads(1);
}
