// SPDX-License-Identifier: MIT
// Fragment analysis (docs/theory.md §7.7): components of the intact-bond graph, their masses,
// extents and sieve sizes, against hand-built cases with known answers.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pelletdem/fragments.hpp"
#include "pelletdem/json_file.hpp"
#include "pelletdem/run_driver.hpp"
#include "pelletdem/scenario.hpp"
#include "test_support.hpp"

namespace {

using pelletdem::FragmentInput;
using pelletdem::Vec3;
constexpr double kR = 1e-3;

/// Equal spheres (radius kR, mass 1 kg) at `positions`, no bonds yet.
FragmentInput spheres(const std::vector<Vec3>& positions) {
  FragmentInput in;
  in.position = positions;
  in.radius.assign(positions.size(), kR);
  in.mass.assign(positions.size(), 1.0);
  return in;
}

void bond(FragmentInput& in, pelletdem::Index a, pelletdem::Index b, bool intact) {
  in.first.push_back(a);
  in.second.push_back(b);
  in.intact.push_back(intact ? 1 : 0);
}

}  // namespace

TEST_CASE("fragments are the components of the intact-bond graph", "[fragments]") {
  FragmentInput in =
      spheres({{0, 0, 0}, {2e-3, 0, 0}, {4e-3, 0, 0}, {6e-3, 0, 0}, {8e-3, 0, 0}, {0, 5e-3, 0}});
  in.mass[4] = 3.0;  // {3, 4} is the heaviest fragment
  bond(in, 0, 1, true);
  bond(in, 1, 2, true);
  bond(in, 2, 3, false);
  bond(in, 3, 4, true);
  const auto a = pelletdem::analyze_fragments(in, 3.15e-3);
  REQUIRE(a.fragments.size() == 3);
  CHECK(a.fragments[0].spheres == 2);  // {3, 4}: 4 kg
  CHECK(a.fragments[0].mass == 4.0);
  CHECK(a.fragments[1].spheres == 3);  // {0, 1, 2}: 3 kg
  CHECK(a.fragments[2].spheres == 1);  // {5}
  CHECK(a.fragment_of == std::vector<std::size_t>{1, 1, 1, 0, 0, 2});
  CHECK(a.fragments[0].centre.x() == Approx((6e-3 + 3 * 8e-3) / 4));
  CHECK(a.total_mass == 8.0);
  CHECK(a.largest_mass_fraction == Approx(0.5));
  CHECK(a.damage_fraction == Approx(0.25));
  // The lone sphere: every extent, the sieve size and d_v are its diameter.
  for (double e : a.fragments[2].extents) CHECK(e == Approx(2 * kR).epsilon(1e-12));
  CHECK(a.fragments[2].equivalent_diameter == Approx(2 * kR).epsilon(1e-12));
  // The chains lie across a 2 mm aperture too (their intermediate extent is a sphere's 2 mm):
  // everything passes 3.15 mm, nothing passes 1.9 mm.
  CHECK(a.fines_mass_fraction == 1.0);
  CHECK(pelletdem::analyze_fragments(in, 1.9e-3).fines_mass_fraction == 0.0);
}

TEST_CASE("a sphere chain broken in the middle gives two chains of known extent", "[fragments]") {
  std::vector<Vec3> line;
  for (int k = 0; k < 10; ++k) line.emplace_back(2 * kR * k, 0, 0);
  FragmentInput in = spheres(line);
  for (int k = 0; k < 9; ++k) bond(in, k, k + 1, k != 4);
  const auto a = pelletdem::analyze_fragments(in, 3.15e-3);
  REQUIRE(a.fragments.size() == 2);
  // Five spheres 2r apart: variance of the centres 8 r², plus r²/5 of each sphere; the ellipsoid
  // of that second moment has the extent 2 sqrt(5 · 8.2) r; across the chain 2 sqrt(5 · r²/5).
  for (const auto& f : a.fragments) {
    CHECK(f.spheres == 5);
    CHECK(f.extents[0] == Approx(2 * std::sqrt(41.0) * kR).epsilon(1e-12));
    CHECK(f.extents[1] == Approx(2 * kR).epsilon(1e-9));
    CHECK(f.extents[2] == Approx(2 * kR).epsilon(1e-9));
    CHECK(f.sieve_size == f.extents[1]);
    CHECK(f.equivalent_diameter == Approx(2 * kR * std::cbrt(5.0)).epsilon(1e-12));
  }
  CHECK(a.fragments[0].centre.x() == Approx(4 * kR));  // spheres 0–4 (the lower index first)
  CHECK(a.fragments[1].centre.x() == Approx(14 * kR));
  CHECK(a.damage_fraction == Approx(1.0 / 9.0));
}

TEST_CASE("a cubic lattice cut into two slabs: extents, sieve sizes, fines", "[fragments]") {
  const double s = 2 * kR;  // lattice spacing
  std::vector<Vec3> points;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) points.emplace_back(s * x, s * y, s * z);
  FragmentInput in = spheres(points);
  const auto id = [](int x, int y, int z) {
    return static_cast<pelletdem::Index>(x + 4 * y + 16 * z);
  };
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        if (x < 3) bond(in, id(x, y, z), id(x + 1, y, z), true);
        if (y < 3) bond(in, id(x, y, z), id(x, y + 1, z), true);
        if (z < 3) bond(in, id(x, y, z), id(x, y, z + 1), z != 1);  // cut between layers 1 and 2
      }
  const auto a = pelletdem::analyze_fragments(in, 10.0 * kR);
  REQUIRE(a.fragments.size() == 2);
  // 4 × 4 × 2 spheres: in-plane variance 1.25 s² = 5 r², through the slab 0.25 s² = r².
  const double in_plane = 2 * std::sqrt(5 * (5.0 + 0.2)) * kR;  // 10.2 r
  const double through = 2 * std::sqrt(5 * (1.0 + 0.2)) * kR;   // 4.9 r
  for (const auto& f : a.fragments) {
    CHECK(f.spheres == 32);
    CHECK(f.extents[0] == Approx(in_plane).epsilon(1e-12));
    CHECK(f.extents[1] == Approx(in_plane).epsilon(1e-12));
    CHECK(f.extents[2] == Approx(through).epsilon(1e-12));
    CHECK(f.sieve_size == Approx(in_plane).epsilon(1e-12));
  }
  CHECK(a.fragments[0].centre.z() == Approx(0.5 * s));
  CHECK(a.fragments[1].centre.z() == Approx(2.5 * s));
  CHECK(a.fines_mass_fraction == 0.0);  // a 10 r sieve holds both slabs (10.2 r)
  CHECK(pelletdem::analyze_fragments(in, 10.5 * kR).fines_mass_fraction == 1.0);
  CHECK(a.damage_fraction == Approx(16.0 / 144.0));
}

TEST_CASE("every run reports its fragments; a compressed pellet's damage matches its breaks",
          "[fragments]") {
  const auto fixtures = std::filesystem::path(PELLETDEM_SOURCE_DIR) / "tests/fixtures/sweep";
  auto& registry = pelletdem::test::builtin_registry();
  auto doc = pelletdem::read_json_file(fixtures / "small_pellet_uniaxial.json");
  doc["stop"] = {{"max_wall_time", 3600}};  // no wall-time stop: slow (sanitizer) builds too
  const auto scenario = pelletdem::load_scenario(doc, fixtures, registry);
  auto run = pelletdem::build_run(scenario, registry);
  pelletdem::RunOptions options;
  options.out_dir = pelletdem::test::scratch_dir("pelletdem_fragments_run");
  options.quiet = true;
  options.overwrite = true;
  const auto summary = pelletdem::run_simulation(scenario, run, options);
  const auto& f = summary.at("fragments");
  CHECK(f["count"].get<std::size_t>() >= 1);
  CHECK(f["damage_fraction"].get<double>() ==
        Approx(summary["bonds_broken"].get<double>() / summary["bonds_initial"].get<double>()));
  CHECK(f["fines_sieve_m"] == 3.15e-3);
  // fragments.csv: the mass fractions add up to 1; the largest sieve size passes everything.
  std::ifstream csv(options.out_dir / "fragments.csv");
  std::string line;
  std::getline(csv, line);
  CHECK(line.rfind("fragment,spheres,mass_kg", 0) == 0);
  double total = 0.0, max_passing = 0.0;
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    total += v.at(11);
    max_passing = std::max(max_passing, v.at(12));
    ++rows;
  }
  CHECK(rows == f["count"].get<std::size_t>());
  CHECK(total == Approx(1.0).epsilon(1e-9));
  CHECK(max_passing == Approx(1.0).epsilon(1e-9));
}
