// SPDX-License-Identifier: MIT
// Bond creation and bookkeeping: T16 (CRM on a simple-cubic lattice), results that do not
// depend on particle numbering, and the bonded run's outputs.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <numeric>
#include <pelletdem/bond_creation.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/random.hpp>
#include <pelletdem/run_driver.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

nlohmann::json cubic_lattice(int n, double r) {
  nlohmann::json spheres = nlohmann::json::array();
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) spheres.push_back(sphere(2.0 * r * Vec3(x, y, z), r));
  return spheres;
}

}  // namespace

TEST_CASE("T16 CRM on a simple-cubic lattice of touching spheres", "[bond][T16]") {
  for (int n : {3, 4, 5}) {
    const auto nn = static_cast<std::size_t>(n);
    auto sim = test::build(test::bonded_scenario(cubic_lattice(n, 0.2e-3), 1.0001));
    CHECK(sim->bonds.size() == 3 * nn * nn * (nn - 1));
    auto diag = test::build(test::bonded_scenario(cubic_lattice(n, 0.2e-3), 1.42));
    CHECK(diag->bonds.size() == 3 * nn * nn * (nn - 1) + 6 * nn * (nn - 1) * (nn - 1));
    // Below √2 no diagonal; below 1 (spheres only touch) no bond at all.
    CHECK(find_bond_pairs(sim->particles, 1.41).size() == 3 * nn * nn * (nn - 1));
    CHECK(find_bond_pairs(sim->particles, 0.9999).empty());
  }
}

namespace {

/// A jittered, bonded 4×4×4 cluster thrown apart by random velocities: bonds break.
nlohmann::json breaking_cluster(const std::vector<std::size_t>& order) {
  Rng rng(5);
  std::vector<nlohmann::json> spheres;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const Vec3 pos = 0.42e-3 * Vec3(x, y, z) +
                         1e-5 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        const Vec3 vel = 1.0 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        spheres.push_back(sphere(pos, 0.2e-3 * (1.0 + 0.05 * rng.uniform(-1, 1)), vel));
      }
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k : order) list.push_back(spheres[k]);
  return test::bonded_scenario(list, 1.2, {{"breakage", true}});
}

}  // namespace

TEST_CASE("Results do not depend on particle numbering", "[bond][determinism]") {
  std::vector<std::size_t> identity(64);
  std::iota(identity.begin(), identity.end(), 0);
  std::vector<std::size_t> shuffled = identity;
  std::reverse(shuffled.begin(), shuffled.end());
  std::swap(shuffled[3], shuffled[40]);
  auto a = test::build(breaking_cluster(identity));
  auto b = test::build(breaking_cluster(shuffled));
  REQUIRE(a->bonds.size() == b->bonds.size());
  REQUIRE(a->dt == b->dt);
  for (int n = 0; n < 3000; ++n) {
    a->step();
    b->step();
  }
  INFO("bonds " << a->bonds.size() << ", broken " << a->breaks.size() << " / " << b->breaks.size());
  CHECK(a->breaks.size() > 5);
  CHECK(a->breaks.size() == b->breaks.size());
  CHECK(a->breaks_by_mode() == b->breaks_by_mode());
  double worst = 0.0;
  for (std::size_t k = 0; k < 64; ++k) {
    // Particle k of run a is particle position(shuffled, k) of run b.
    const auto kb =
        static_cast<std::size_t>(std::find(shuffled.begin(), shuffled.end(), k) - shuffled.begin());
    worst = std::max(worst, (a->particles.position[k] - b->particles.position[kb]).norm());
  }
  CHECK(worst < 1e-12);  // metres: rounding only
}

TEST_CASE("A bonded run writes breaks.csv, the bond network and bond counts", "[bond][outputs]") {
  std::vector<std::size_t> identity(64);
  std::iota(identity.begin(), identity.end(), 0);
  auto doc = breaking_cluster(identity);
  doc["stop"] = {{"max_steps", 3000}};
  doc["output"] = {{"vtk_frames", 3}};
  auto scenario = load_scenario(doc, ".", test::builtin_registry());
  auto run = build_run(scenario, test::builtin_registry());
  auto& sim = run.simulation;
  RunOptions options;
  options.out_dir = test::scratch_dir("pelletdem_bond_outputs");
  options.quiet = true;
  std::filesystem::remove_all(options.out_dir);
  const auto summary = run_simulation(scenario, run, options);
  const auto& bonds = summary["bonds"];
  CHECK(bonds["bonds_initial"] == sim->bonds_initial());
  CHECK(bonds["coordination_number"].get<double>() ==
        Approx(static_cast<double>(sim->bonds_initial()) / 64.0));
  CHECK(bonds["coordination_number_z"].get<double>() ==
        Approx(2.0 * static_cast<double>(sim->bonds_initial()) / 64.0));
  CHECK(bonds["bonds_broken"] == sim->breaks.size());
  const auto modes = sim->breaks_by_mode();
  CHECK(bonds["bonds_broken_by_mode"]["tension"] == modes[0]);
  std::ifstream csv(options.out_dir / "breaks.csv");
  std::string line;
  std::size_t rows = 0;
  std::getline(csv, line);
  CHECK(line.rfind("time_s,step,particle_a,particle_b", 0) == 0);
  while (std::getline(csv, line)) ++rows;
  CHECK(rows == sim->breaks.size());
  CHECK(std::filesystem::exists(options.out_dir / "bonds.pvd"));
  CHECK(std::filesystem::exists(options.out_dir / "bonds_000000.vtp"));
}

TEST_CASE("Target coordination number: exact CRM on a cubic lattice and a random packing",
          "[bond][cn]") {
  const int n = 4;
  const double nearest = 3.0 * n * n * (n - 1), diagonal = 6.0 * n * (n - 1) * (n - 1),
               count = n * n * n;
  SECTION("cubic lattice: all nearest neighbours, then all face diagonals") {
    for (double bonds : {nearest, nearest + diagonal}) {
      auto doc = test::bonded_scenario(cubic_lattice(n, 0.2e-3));
      doc["bond"].erase("contact_radius_multiplier");
      doc["bond"]["target_coordination_number"] = bonds / count;
      auto sim = test::build(doc);
      CHECK(static_cast<double>(sim->bonds.size()) == bonds);
      const double crm = sim->bond_creation.contact_radius_multiplier;
      if (bonds == nearest) CHECK(crm == Approx(0.5 * (1.0 + std::sqrt(2.0))).epsilon(1e-9));
      if (bonds > nearest)
        CHECK(crm == Approx(0.5 * (std::sqrt(2.0) + std::sqrt(3.0))).epsilon(1e-9));
    }
  }
  SECTION("jittered packing: reached CN equals the request within 1/N") {
    std::vector<std::size_t> identity(64);
    std::iota(identity.begin(), identity.end(), 0);
    for (double cn : {1.5, 2.2, 3.49}) {
      auto doc = breaking_cluster(identity);
      doc["bond"].erase("contact_radius_multiplier");
      doc["bond"]["target_coordination_number"] = cn;
      auto sim = test::build(doc);
      const double reached = static_cast<double>(sim->bonds.size()) / 64.0;
      INFO("requested " << cn << ", reached " << reached << " at CRM "
                        << sim->bond_creation.contact_radius_multiplier);
      CHECK(std::abs(reached - cn) <= 1.0 / 64.0);
      CHECK(sim->bond_creation.contact_radius_multiplier >= 1.0);
    }
  }
  SECTION("both CRM and target CN is an error") {
    auto doc = test::bonded_scenario(cubic_lattice(2, 0.2e-3), 1.1);
    doc["bond"]["target_coordination_number"] = 1.0;
    try {
      test::build(doc);
      FAIL("accepted both");
    } catch (const InputError& e) {
      CHECK(e.pointer() == "/bond/target_coordination_number");
    }
  }
}

TEST_CASE("Target mass sets the particle density from the actual solid volume", "[particles]") {
  auto doc = test::minimal_scenario();
  doc["particles"]["target_mass"] = 1e-6;
  auto sim = test::build(doc);
  const double volume = 2.0 * 4.0 / 3.0 * kPi * 1e-9;
  CHECK(sim->particles.mass[0] + sim->particles.mass[1] == Approx(1e-6).epsilon(1e-12));
  CHECK(sim->materials[sim->particles.material[0]].density == Approx(1e-6 / volume).epsilon(1e-12));
}

namespace {

/// FNV-1a over the bytes of every position, velocity and angular velocity.
std::uint64_t state_hash(const Simulation& sim) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&](const Vec3& v) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(v.data());
    for (std::size_t k = 0; k < 3 * sizeof(double); ++k) h = (h ^ bytes[k]) * 1099511628211ULL;
  };
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    mix(sim.particles.position[i]);
    mix(sim.particles.velocity[i]);
    mix(sim.particles.angular_velocity[i]);
  }
  return h;
}

}  // namespace

TEST_CASE("A scene above every OpenMP threshold is bit-identical for 1, 2 and 3 threads",
          "[determinism][threads]") {
  // 14³ = 2744 bonded spheres (> 2048: the integrator's parallel loops; > 512: the per-particle
  // bond sums; > 512 bonds: several bond-kernel chunks) thrown inwards, so bonds break. The
  // parallel contact loops (> 64 contacts) are compared by the next test's loose lattice, the
  // contact gather's several chunks (> 4096 neighbour slots) by test_contact_scatter.cpp.
  Rng rng(5);
  constexpr int kSide = 14;
  const auto spheres = test::jittered_cube(kSide, 0.42e-3, 0.2e-3, rng, [&](const Vec3& pos) {
    const Vec3 inward = -1000.0 * (pos - Vec3::Constant(0.42e-3 * (kSide - 1) / 2.0));
    return Vec3(inward + 0.5 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
  });
  const auto doc = test::bonded_scenario(spheres, 1.2, {{"breakage", true}});
  std::vector<std::uint64_t> hashes;
  std::size_t breaks = 0, bonds = 0, particles = 0;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    auto sim = test::build(doc);
    for (int n = 0; n < 1000; ++n) sim->step();
    hashes.push_back(state_hash(*sim));
    breaks = sim->breaks.size();
    bonds = sim->bonds.size();
    particles = sim->particles.size();
  }
  omp_set_num_threads(1);
  INFO("particles " << particles << ", bonds " << bonds << ", breaks " << breaks);
  CHECK(particles > 2048);
  CHECK(bonds > 2 * 512);
  CHECK(breaks > 100);
  CHECK(hashes[0] == hashes[1]);
  CHECK(hashes[0] == hashes[2]);
}

TEST_CASE("State after a breaking, colliding run is bit-identical for 1 and 2 threads",
          "[determinism][threads]") {
  Rng rng(21);
  const auto spheres = test::jittered_cube(6, 0.42e-3, 0.2e-3, rng, [&](const Vec3&) {
    return Vec3(1.5 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
  });
  const auto bonded = test::bonded_scenario(spheres, 1.2, {{"breakage", true}});
  // An unbonded, initially overlapping lattice with friction and rolling friction: many contacts.
  auto loose = test::minimal_scenario();
  loose["interactions"][0]["rolling_friction"] = 0.2;
  loose["particles"]["inline"] = nlohmann::json::array();
  for (int k = 0; k < 216; ++k) {
    const Vec3 pos = 0.39e-3 * Vec3(k % 6, (k / 6) % 6, k / 36);
    loose["particles"]["inline"].push_back(
        sphere(pos, 0.2e-3, Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0)));
  }
  loose["domain"] = {{"min", {-0.1, -0.1, -0.1}}, {"max", {0.1, 0.1, 0.1}}};
  for (const auto& doc : {bonded, loose}) {
    std::vector<std::uint64_t> hashes;
    std::size_t breaks = 0, contacts = 0, bonds = 0;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      auto sim = test::build(doc);
      bonds = sim->bonds.size();
      for (int n = 0; n < 3000; ++n) {
        sim->step();
        contacts = std::max(contacts, sim->pair_contacts().size());
      }
      hashes.push_back(state_hash(*sim));
      breaks = sim->breaks.size();
    }
    omp_set_num_threads(1);
    INFO("bonds " << bonds << ", breaks " << breaks << ", max contacts " << contacts);
    CHECK((bonds > 64 || contacts > 64));  // a loop ran in parallel
    if (bonds > 0) CHECK(breaks > 10);
    CHECK(hashes[0] == hashes[1]);
  }
}
