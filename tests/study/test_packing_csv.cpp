// SPDX-License-Identifier: MIT
// Packing CSV files: exact round trip, and errors that name the line and the problem.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <pelletdem/error.hpp>
#include <pelletdem/packing_csv.hpp>
#include <pelletdem/random.hpp>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using pelletdem::Sphere;
using pelletdem::Vec3;

const std::string kPointer = "/particles/file/path";

/// A fresh directory per test case, removed afterwards.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() / ("pelletdem_packing_csv_" + std::to_string(::getpid()) +
                                         "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  fs::path file(const std::string& name, const std::string& content) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << content;
    return p;
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// The InputError of reading `file` ("" rule and pointer if it reads fine).
pelletdem::InputError read_error(const fs::path& file,
                                 std::optional<double> tolerance = std::nullopt) {
  try {
    (void)pelletdem::read_packing_csv(file, kPointer, tolerance);
  } catch (const pelletdem::InputError& e) {
    return e;
  }
  FAIL("reading " << file.filename() << " did not throw InputError");
  return pelletdem::InputError("", "");
}

}  // namespace

TEST_CASE("write_packing_csv then read_packing_csv is bit-exact", "[packing_csv]") {
  const TempDir dir;
  std::vector<Sphere> spheres{
      {Vec3(0.0, -0.0, 1.0 / 3.0), 1e-3},
      {Vec3(0.1, 0.2, 0.3), std::nextafter(1e-3, 1.0)},
      {Vec3(-2.5e-3 / 7.0, 1e-300, -1234.5678901234567), 2.0 / 3.0 * 1e-3},
      {Vec3(std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
            -std::numeric_limits<double>::epsilon()),
       std::numeric_limits<double>::min()},
  };
  pelletdem::Rng rng(42);
  for (int k = 0; k < 500; ++k) {
    spheres.push_back(Sphere{
        Vec3(rng.uniform(-1, 1), rng.uniform(-1e-3, 1e-3), rng.uniform(0, 1e6) * rng.uniform()),
        rng.uniform(1e-6, 1e-2)});
  }
  const fs::path file = dir.path() / "packing.csv";
  pelletdem::write_packing_csv(file, spheres);
  const auto back = pelletdem::read_packing_csv(file, kPointer);
  REQUIRE(back.size() == spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    INFO("sphere " << i);
    for (int a = 0; a < 3; ++a) {
      CHECK(std::signbit(back[i].position[a]) == std::signbit(spheres[i].position[a]));
      CHECK(back[i].position[a] == spheres[i].position[a]);
    }
    CHECK(back[i].radius == spheres[i].radius);
  }

  SECTION("the header is x,y,z,r,id and ids count from 0") {
    std::ifstream in(file);
    std::string header, first;
    std::getline(in, header);
    std::getline(in, first);
    CHECK(header == "x,y,z,r,id");
    CHECK(first.substr(first.rfind(',') + 1) == "0");
  }
}

TEST_CASE("packing files: columns in any order, optional id, comments and blank lines",
          "[packing_csv]") {
  const TempDir dir;
  std::vector<std::uint64_t> ids;
  const auto spheres = pelletdem::read_packing_csv(
      dir.file("p.csv",
               "# a comment\n\nid, r, z, y, x\n7, 1e-3, 3, 2, 1\n\n# another\n8,2e-3,6,5,4\n"),
      kPointer, std::nullopt, &ids);
  REQUIRE(spheres.size() == 2);
  CHECK(ids == std::vector<std::uint64_t>{7, 8});
  CHECK(spheres[0].position == Vec3(1, 2, 3));
  CHECK(spheres[0].radius == 1e-3);
  CHECK(spheres[1].position == Vec3(4, 5, 6));
  CHECK(spheres[1].radius == 2e-3);
}

TEST_CASE("packing file errors name the file, the line and the problem", "[packing_csv]") {
  const TempDir dir;

  SECTION("an id that is not a non-negative integer, or repeats") {
    for (const char* bad : {"-1", "1.5", "x", "1e3"}) {
      const auto e = read_error(dir.file(
          "bad_id.csv", std::string("x,y,z,r,id\n0,0,0,1e-3,0\n") + "3e-3,0,0,1e-3," + bad + "\n"));
      CHECK(e.pointer() == kPointer);
      CHECK_THAT(e.what(), Catch::Contains("bad_id.csv line 3: bad id"));
    }
    const auto e =
        read_error(dir.file("dup_id.csv", "x,y,z,r,id\n0,0,0,1e-3,4\n3e-3,0,0,1e-3,4\n"));
    CHECK_THAT(e.what(), Catch::Contains("dup_id.csv line 3: id 4 repeats line 2"));
  }

  SECTION("bad number") {
    const auto e = read_error(dir.file("bad_number.csv", "x,y,z,r\n0,0,0,1e-3\n0,abc,0,1e-3\n"));
    CHECK(e.pointer() == kPointer);
    CHECK_THAT(e.rule(), Contains("bad_number.csv") && Contains("line 3") && Contains("'abc'") &&
                             Contains("column y"));
  }
  SECTION("bad number counts comment and blank lines") {
    const auto e =
        read_error(dir.file("counted.csv", "# header next\nx,y,z,r\n\n0,0,0,1e-3\n1,2,3,0.5mm\n"));
    CHECK_THAT(e.rule(), Contains("line 5") && Contains("column r"));
  }
  SECTION("empty cell") {
    const auto e = read_error(dir.file("empty_cell.csv", "x,y,z,r\n0,0,,1e-3\n"));
    CHECK_THAT(e.rule(), Contains("line 2") && Contains("column z"));
  }
  SECTION("non-finite number") {
    const auto e = read_error(dir.file("inf.csv", "x,y,z,r\ninf,0,0,1e-3\n"));
    CHECK_THAT(e.rule(), Contains("line 2") && Contains("column x"));
  }
  SECTION("negative radius") {
    const auto e = read_error(
        dir.file("negative_radius.csv", "x,y,z,r\n0,0,0,1e-3\n3e-3,0,0,1e-3\n6e-3,0,0,-1e-3\n"));
    CHECK(e.pointer() == kPointer);
    CHECK_THAT(e.rule(), Contains("line 4") && Contains("radius must be > 0"));
  }
  SECTION("zero radius") {
    const auto e = read_error(dir.file("zero_radius.csv", "x,y,z,r\n0,0,0,0\n"));
    CHECK_THAT(e.rule(), Contains("line 2") && Contains("radius must be > 0"));
  }
  SECTION("wrong column count") {
    const auto e = read_error(dir.file("columns.csv", "x,y,z,r,id\n0,0,0,1e-3,0\n3e-3,0,0,1e-3\n"));
    CHECK_THAT(e.rule(), Contains("line 3") && Contains("expected 5 columns, found 4"));
  }
  SECTION("too many columns") {
    const auto e = read_error(dir.file("extra.csv", "x,y,z,r\n0,0,0,1e-3,9\n"));
    CHECK_THAT(e.rule(), Contains("line 2") && Contains("expected 4 columns, found 5"));
  }
  SECTION("missing header column") {
    const auto e = read_error(dir.file("no_z.csv", "x,y,r\n0,0,1e-3\n"));
    CHECK(e.pointer() == kPointer);
    CHECK_THAT(e.rule(), Contains("line 1") && Contains("header must name the columns x,y,z,r"));
  }
  SECTION("unknown column") {
    const auto e = read_error(dir.file("mass.csv", "x,y,z,r,mass\n0,0,0,1e-3,1e-6\n"));
    CHECK_THAT(e.rule(), Contains("line 1") && Contains("unknown column 'mass'"));
  }
  SECTION("no spheres") {
    const auto e = read_error(dir.file("header_only.csv", "x,y,z,r\n"));
    CHECK_THAT(e.rule(), Contains("no spheres"));
  }
  SECTION("missing file") {
    const auto e = read_error(dir.path() / "absent.csv");
    CHECK(e.pointer() == kPointer);
    CHECK_THAT(e.rule(), Contains("absent.csv"));
  }
}

TEST_CASE("the overlap tolerance detects overlapping spheres", "[packing_csv]") {
  const TempDir dir;
  // Spheres 2 and 3 (data rows) overlap by 0.2 mm = 20 % of the smaller radius (1 mm).
  const fs::path file = dir.file(
      "overlap.csv", "x,y,z,r\n-1e-2,0,0,1e-3\n0,0,0,1e-3\n1.8e-3,0,0,1e-3\n1e-2,0,0,1e-3\n");
  CHECK(pelletdem::read_packing_csv(file, kPointer).size() ==
        4);  // not checked without a tolerance
  CHECK(pelletdem::read_packing_csv(file, kPointer, 0.25).size() == 4);

  const auto e = read_error(file, 0.1);
  CHECK(e.pointer() == kPointer);
  CHECK_THAT(e.rule(),
             Contains("overlap.csv") && Contains("spheres 2 and 3") && Contains("overlap"));

  SECTION("spheres that just touch pass a zero tolerance") {
    const fs::path touching =
        dir.file("touching.csv", "x,y,z,r\n0,0,0,1e-3\n2e-3,0,0,1e-3\n0,5e-3,0,1e-3\n");
    CHECK(pelletdem::read_packing_csv(touching, kPointer, 0.0).size() == 3);
  }
}

TEST_CASE("a packing file's id column becomes the particle ids of the run", "[packing_csv]") {
  const TempDir dir;
  const auto file = dir.file("ids.csv", "x,y,z,r,id\n0,0,0,1e-3,101\n3e-3,0,0,1e-3,7\n");
  auto doc = pelletdem::test::minimal_scenario();
  doc["particles"] = {{"material", "grain"}, {"file", {{"path", file.string()}}}};
  const auto sim = pelletdem::test::build(doc);
  std::vector<std::uint64_t> ids(sim->particles.id.begin(), sim->particles.id.end());
  std::sort(ids.begin(), ids.end());
  CHECK(ids == std::vector<std::uint64_t>{7, 101});
  // Without the column: the 0-based row order.
  const auto plain = dir.file("plain.csv", "x,y,z,r\n0,0,0,1e-3\n3e-3,0,0,1e-3\n");
  doc["particles"]["file"]["path"] = plain.string();
  const auto sim2 = pelletdem::test::build(doc);
  std::vector<std::uint64_t> ids2(sim2->particles.id.begin(), sim2->particles.id.end());
  std::sort(ids2.begin(), ids2.end());
  CHECK(ids2 == std::vector<std::uint64_t>{0, 1});
}
