// SPDX-License-Identifier: MIT
// VTK frames in the three encodings of /output/vtk_format (vtp_file.hpp): written and read back
// (vtk_reader.hpp) they hold the same values, bit for bit, and a damaged binary frame is an
// error naming the file, never a wrong number.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <pelletdem/error.hpp>
#include <pelletdem/vtk_reader.hpp>
#include <pelletdem/vtk_writer.hpp>
#include <pelletdem/vtp_file.hpp>
#include <sstream>

#include "test_support.hpp"

using namespace pelletdem;
namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ParticleStore three_spheres() {
  ParticleStore p;
  for (int k = 0; k < 3; ++k) {
    ParticleInit init;
    init.position = Vec3(0.1 * k, 1.0 / 3.0 + k, -2e-7 * k);
    init.radius = 1e-3 * (1 + k);
    init.velocity = Vec3(std::sqrt(2.0), -k, 1e-300);
    p.add(init, 1000.0 / 3.0);
  }
  return p;
}

}  // namespace

TEST_CASE("Base64 round trips and refuses what is not base64", "[vtk]") {
  for (const std::string& s : {std::string(), std::string("f"), std::string("fo"),
                               std::string("foo"), std::string("foob"), std::string("\0\xff", 2)}) {
    std::string back;
    REQUIRE(base64_decode(base64_encode(s), back));
    CHECK(back == s);
  }
  CHECK(base64_encode("foobar") == "Zm9vYmFy");  // RFC 4648 §10
  CHECK(base64_encode("fooba") == "Zm9vYmE=");
  std::string out;
  CHECK(!base64_decode("Zm9v*mFy", out));
}

TEST_CASE("A particle frame reads back the same in ascii, binary and base64", "[vtk]") {
  const fs::path dir = test::scratch_dir("pelletdem_vtp_encoding");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const ParticleStore p = three_spheres();
  const std::vector<std::size_t> fragment{0, 1, 0};
  const std::vector<std::uint8_t> debris{0, 1, 0};
  std::vector<std::vector<double>> positions, ids, debris_flags, velocity;
  for (VtkEncoding e : {VtkEncoding::ascii, VtkEncoding::binary, VtkEncoding::base64}) {
    const fs::path f = dir / ("p" + std::to_string(static_cast<int>(e)) + ".vtp");
    write_particles_vtp(f, p, &fragment, &debris, e);
    const std::string text = read_text(f);
    positions.push_back(vtk_data_array(text, "position", 3, f));
    ids.push_back(vtk_data_array(text, "id", 1, f));
    debris_flags.push_back(vtk_data_array(text, "debris", 1, f));
    velocity.push_back(vtk_data_array(text, "velocity", 3, f));
    const FragmentInput in = read_fragment_frame(f, {});
    CHECK(in.radius == p.radius);
    CHECK(in.mass == p.mass);
  }
  for (std::size_t k = 1; k < 3; ++k) {
    CHECK(positions[k] == positions[0]);  // %.17g ascii is exact for doubles
    CHECK(ids[k] == ids[0]);
    CHECK(debris_flags[k] == debris_flags[0]);
    CHECK(velocity[k] == velocity[0]);
  }
  CHECK(debris_flags[0] == std::vector<double>{0, 1, 0});
  // A binary frame cut short is refused with the file named.
  const fs::path binary = dir / "p1.vtp";
  const std::string text = read_text(binary);
  const std::string cut = text.substr(0, text.size() - 200);
  CHECK_THROWS_AS(vtk_data_array(cut, "torque", 3, binary), InputError);
}
