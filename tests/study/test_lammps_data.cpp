// SPDX-License-Identifier: MIT
// LAMMPS data files (lammps_data.hpp): the spheres and the bond list of a bpm/sphere or sphere
// file, errors that name the line, and a scenario that runs on exactly the file's bonds
// (/bond/bonds_from_file) whatever the CRM would have bonded.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <pelletdem/error.hpp>
#include <pelletdem/lammps_data.hpp>
#include <pelletdem/scenario.hpp>
#include <set>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path dir =
      fs::temp_directory_path() / ("pelletdem_lammps_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

/// Four spheres of 1 mm diameter (in mm: length unit 1e-3 m) in a row, 1 mm apart but the last
/// 3 mm away; bonds 1-2, 2-3 and 1-4 (the last far beyond any CRM), not 3-4.
const std::string kPellet = R"(LAMMPS data file written by a test

4 atoms
3 bonds
1 atom types
1 bond types
-5 5 xlo xhi
-5 5 ylo yhi
-5 5 zlo zhi

Masses

1 1.0

Atoms # bpm/sphere

10 1 1 1.0 1000 0 0 0 0 0 0
20 1 1 1.0 1000 1 0 0 0 0 0
30 1 1 1.2 1000 2 0 0 0 0 0
40 1 1 1.0 1000 5 0 0 0 0 0

Velocities

10 0 0 0 0 0 0
20 0 0 0 0 0 0
30 0 0 0 0 0 0
40 0 0 0 0 0 0

Bonds

1 1 10 20
2 1 30 20
3 1 40 10
)";

std::string error_of(const std::string& text) {
  try {
    (void)pelletdem::read_lammps_data(write("bad.data", text), "/particles/file/path");
  } catch (const pelletdem::InputError& e) {
    CHECK(std::string(e.pointer()) == "/particles/file/path");
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("a bpm/sphere data file gives its spheres, ids and bonds", "[lammps_data]") {
  const auto data =
      pelletdem::read_lammps_data(write("pellet.data", kPellet), "/particles/file/path", 1e-3);
  REQUIRE(data.spheres.size() == 4);
  CHECK(data.ids == std::vector<std::uint64_t>{10, 20, 30, 40});
  CHECK(data.spheres[2].radius == Approx(0.6e-3).epsilon(1e-15));
  CHECK(data.spheres[3].position.x() == Approx(5e-3).epsilon(1e-15));
  using Pair = std::pair<std::uint64_t, std::uint64_t>;
  CHECK(data.bonds == std::vector<Pair>{{10, 20}, {30, 20}, {40, 10}});
}

TEST_CASE("the sphere layout is read by its column count", "[lammps_data]") {
  const std::string sphere = R"(title
2 atoms
Atoms

1 1 0.002 2500 0 0 0
2 1 0.002 2500 0.002 0 0
)";
  const auto data = pelletdem::read_lammps_data(write("two.data", sphere), "/p");
  REQUIRE(data.spheres.size() == 2);
  CHECK(data.spheres[1].radius == 1e-3);
  CHECK(data.bonds.empty());
}

TEST_CASE("a malformed data file is refused naming the line", "[lammps_data]") {
  CHECK_THAT(error_of(replaced(kPellet, "4 atoms", "5 atoms")),
             Contains("declares 5 atoms, the Atoms section has 4"));
  CHECK_THAT(error_of(replaced(kPellet, "3 1 40 10", "3 1 40 99")),
             Contains("line 33: the bond names atom-ID 99"));
  CHECK_THAT(error_of(replaced(kPellet, "3 1 40 10", "3 1 20 10")),
             Contains("line 33: atoms 20 and 10 are bonded twice"));
  CHECK_THAT(error_of(replaced(kPellet, "3 1 40 10", "3 1 40 40")), Contains("with itself"));
  CHECK_THAT(error_of(replaced(kPellet, "Atoms # bpm/sphere", "Atoms # full")),
             Contains("line 15: atom style 'full' is not read"));
  CHECK_THAT(error_of(replaced(kPellet, "30 1 1 1.2", "30 1 1 -1.2")),
             Contains("line 19: diameter must be > 0"));
  CHECK_THAT(error_of(replaced(kPellet, "20 1 1 1.0 1000 1 0 0 0 0 0", "20 1 1 1.0 1000 1 0")),
             Contains("line 18: 7 columns, expected 8"));
  CHECK_THAT(error_of(replaced(kPellet, "10 1 1 1.0 1000 0 0 0", "10 1 1 1.0 1000 0 zero 0")),
             Contains("line 17: y 'zero' is not a number"));
  CHECK_THAT(error_of(replaced(kPellet, "10 1 1 1.0 1000 0 0 0", "+10 1 1 1.0 1000 0 0 0")),
             Contains("line 17: atom-ID '+10' is not a positive integer"));  // not a keyword
  CHECK_THAT(error_of(replaced(kPellet, "40 1 1 1.0", "20 1 1 1.0")),
             Contains("atom-ID 20 appears twice"));
  CHECK_THAT(error_of(replaced(kPellet, "3 bonds", "2 bonds")),
             Contains("declares 2 bonds, the Bonds section has 3"));
}

TEST_CASE("bonds_from_file bonds exactly the file's pairs", "[lammps_data]") {
  const fs::path file = write("pellet.data", kPellet);
  nlohmann::json doc = pelletdem::test::bonded_scenario(nlohmann::json::array());
  doc["particles"].erase("inline");
  doc["particles"]["file"] = {
      {"path", file.string()}, {"format", "lammps_data"}, {"length_unit_m", 1e-3}};
  doc["bond"].erase("contact_radius_multiplier");
  doc["bond"]["bonds_from_file"] = true;
  auto sim = pelletdem::test::build(doc);
  const auto& p = sim->particles;
  REQUIRE(sim->bonds.size() == 3);
  std::set<std::pair<std::uint64_t, std::uint64_t>> got;
  for (std::size_t b = 0; b < sim->bonds.size(); ++b) {
    const auto a = p.id[sim->bonds.first[b]], c = p.id[sim->bonds.second[b]];
    CHECK(a < c);  // the first end is the lower id
    got.emplace(a, c);
  }
  CHECK(got == std::set<std::pair<std::uint64_t, std::uint64_t>>{{10, 20}, {20, 30}, {10, 40}});

  SECTION("it needs a LAMMPS file") {
    doc["particles"]["file"]["format"] = "csv";
    CHECK(pelletdem::test::input_error_pointer([&] { pelletdem::test::build(doc); }) ==
          "/bond/bonds_from_file");
  }
  SECTION("and a file that lists bonds") {
    std::string no_bonds = kPellet.substr(0, kPellet.find("Bonds\n"));
    no_bonds = replaced(no_bonds, "3 bonds", "0 bonds");
    doc["particles"]["file"]["path"] = write("no_bonds.data", no_bonds).string();
    CHECK(pelletdem::test::input_error_pointer([&] { pelletdem::test::build(doc); }) ==
          "/bond/bonds_from_file");
  }
  SECTION("and no CRM beside it") {
    doc["bond"]["contact_radius_multiplier"] = 1.2;
    CHECK(pelletdem::test::input_error_pointer([&] { pelletdem::test::build(doc); }) ==
          "/bond/contact_radius_multiplier");
  }
}
