// SPDX-License-Identifier: MIT
// The contact load scatter runs in parallel over particles and adds each particle's contact
// loads in batch order (simulation.cpp, Simulation::scatter): with two threads, every particle's
// force and torque equal, bit for bit, the serial sum over the batch, F on the first sphere and
// −F on the second, in batch order.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <pelletdem/neighbor_list.hpp>
#include <pelletdem/random.hpp>
#include <pelletdem/state_archive.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

TEST_CASE("The parallel contact scatter adds each particle's loads in batch order",
          "[contact][scatter][threads]") {
  auto doc = test::minimal_scenario();
  doc["interactions"][0]["rolling_friction"] = 0.2;
  doc["particles"]["inline"] = nlohmann::json::array();
  // A compressed lattice of 14³ spheres (more than the scatter's parallel threshold), each
  // overlapping its neighbours, with random velocities and spins so every load term is live.
  Rng rng(7);
  for (int z = 0; z < 14; ++z)
    for (int y = 0; y < 14; ++y)
      for (int x = 0; x < 14; ++x)
        doc["particles"]["inline"].push_back(
            sphere(1.98e-3 * Vec3(x, y, z), rng.uniform(0.99e-3, 1.01e-3),
                   Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)),
                   Vec3(rng.uniform(-300, 300), rng.uniform(-300, 300), rng.uniform(-300, 300))));
  doc["time_step"] = {{"mode", "fixed"}, {"value", 1e-8}};
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  auto sim = test::build(doc);
  for (int n = 0; n < 5; ++n) sim->step();
  omp_set_num_threads(threads);
  const PairContactBatch& c = sim->pair_contacts();
  REQUIRE(c.size() > 2 * sim->particles.size());  // a cubic lattice: three per sphere inside
  REQUIRE(sim->neighbors.size() > 4096);          // the contact gather ran in several chunks
  std::vector<Vec3> force(sim->particles.size(), Vec3::Zero());
  std::vector<Vec3> torque(sim->particles.size(), Vec3::Zero());
  for (std::size_t k = 0; k < c.size(); ++k) {
    force[c.first[k]] += c.force_on_first[k];
    force[c.second[k]] -= c.force_on_first[k];
    torque[c.first[k]] += c.torque_on_first[k];
    torque[c.second[k]] += c.torque_on_second[k];
  }
  std::size_t differ = 0;
  for (std::size_t i = 0; i < force.size(); ++i)
    if (std::memcmp(force[i].data(), sim->particles.force[i].data(), sizeof(Vec3)) != 0 ||
        std::memcmp(torque[i].data(), sim->particles.torque[i].data(), sizeof(Vec3)) != 0)
      ++differ;
  CHECK(differ == 0);
}

TEST_CASE("The neighbour list's per-particle index, and a restored list it refuses",
          "[contact][scatter]") {
  NeighborList list;
  list.first = {0, 0, 1, 2};
  list.second = {1, 3, 3, 3};
  list.index_particles(4);
  CHECK(list.first_offset == std::vector<std::size_t>{0, 2, 3, 4, 4});
  CHECK(list.second_offset == std::vector<std::size_t>{0, 0, 1, 1, 4});
  CHECK(list.as_second == std::vector<std::uint32_t>{0, 1, 2, 3});
  const auto refused = [](std::vector<Index> first, std::vector<Index> second, std::size_t n) {
    NeighborList bad;
    bad.first = std::move(first);
    bad.second = std::move(second);
    CHECK_THROWS_AS(bad.index_particles(n), StateFormatError);
  };
  refused({1, 0}, {2, 1}, 3);  // not sorted by key
  refused({0, 0}, {1, 1}, 3);  // a pair twice
  refused({1}, {1}, 3);        // i = j
  refused({2}, {1}, 3);        // i > j
  refused({0}, {3}, 3);        // j beyond the particles
}

TEST_CASE(
    "Few contacts a particle: the serial scatter and the sparse rolling limit give the bits "
    "of the dense paths",
    "[contact][scatter]") {
  // A 6³ lattice of colliding, spinning spheres on a floor (540 sphere contacts and the floor's,
  // dense paths), and the same lattice with 9 261 idle spheres far away appended: then the
  // scatter loops over the batch and the CDT limit is formed for the contacts' particles only.
  // Inline spheres keep their order, so the lattice's contacts come in the same order, and its
  // motion must be the same bit for bit.
  const auto lattice_run = [](bool idle) {
    auto doc = test::minimal_scenario();
    doc["interactions"][0]["rolling_friction"] = 0.2;
    doc["particles"]["inline"] = nlohmann::json::array();
    Rng rng(9);
    for (int z = 0; z < 6; ++z)
      for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 6; ++x)
          doc["particles"]["inline"].push_back(
              sphere(1.98e-3 * Vec3(x, y, z), rng.uniform(0.99e-3, 1.01e-3),
                     Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)),
                     Vec3(rng.uniform(-300, 300), rng.uniform(-300, 300), rng.uniform(-300, 300))));
    for (int k = 0; idle && k < 21 * 21 * 21; ++k)
      doc["particles"]["inline"].push_back(
          sphere(Vec3(0.1, 0.1, 0.1) + 3e-3 * Vec3(k % 21, (k / 21) % 21, k / 441), 1e-3));
    doc["geometry"] = {
        {{"name", "floor"},
         {"model", "plane"},
         {"material", "grain"},
         {"params", {{"point", {0.0, 0.0, -0.98e-3}}, {"normal", {0.0, 0.0, 1.0}}}}}};
    doc["time_step"] = {{"mode", "fixed"}, {"value", 1e-8}};
    auto sim = test::build(doc);
    for (int n = 0; n < 20; ++n) sim->step();
    const std::size_t pairs = sim->pair_contacts().size(), n = sim->particles.size();
    CHECK(pairs > 400);
    CHECK(sim->wall_contacts().size() > 10);  // the floor holds the bottom layer
    CHECK((16 * pairs < n) == idle);  // which paths ran: few contacts a particle only with idle
    std::vector<double> state;
    for (std::size_t i = 0; i < 216; ++i)
      for (const auto* v : {&sim->particles.position[i], &sim->particles.velocity[i],
                            &sim->particles.angular_velocity[i], &sim->particles.force[i],
                            &sim->particles.torque[i]})
        state.insert(state.end(), v->data(), v->data() + 3);
    return state;
  };
  const std::vector<double> dense = lattice_run(false), sparse = lattice_run(true);
  REQUIRE(dense.size() == sparse.size());
  CHECK(std::memcmp(dense.data(), sparse.data(), dense.size() * sizeof(double)) == 0);
}
