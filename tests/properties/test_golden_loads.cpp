// SPDX-License-Identifier: MIT
// Golden loads: for a fixed set of small configurations per built-in plugin, the force and
// torque on every particle after a few steps, compared with tests/golden/loads.json to 1e-12
// (relative to the largest load of the case). A change of any law shows up here even when the
// analytic tests still pass; regenerate on purpose only, with
//   PELLETDEM_REGENERATE_GOLDEN=1 build/bin/pelletdem_tests "[golden]"
// and say in the commit why the loads changed.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;
using Json = nlohmann::json;

namespace {

const std::filesystem::path kGolden =
    std::filesystem::path(PELLETDEM_SOURCE_DIR) / "tests" / "golden" / "loads.json";

/// Four spheres in a slightly zig-zag chain with fixed velocities and spins (no randomness).
Json cluster() {
  Json s = Json::array();
  const double r = 0.2e-3;
  for (int k = 0; k < 4; ++k) {
    const Vec3 x(k * 0.39e-3, (k % 2) * 0.05e-3, (k == 2) * 0.03e-3);
    const Vec3 v(1e-3 * (k - 1.5), 2e-4 * (k % 3), -3e-4 * (k == 1));
    const Vec3 w(5.0 * (k == 0), -7.0 * (k == 3), 3.0 * (k - 2));
    s.push_back(sphere(x, r, v, w));
  }
  return s;
}

/// The configurations: name → scenario document.
std::vector<std::pair<std::string, Json>> cases() {
  std::vector<std::pair<std::string, Json>> list;
  // Hertz–Mindlin: overlapping pairs sliding and spinning, and a sphere on a plate.
  for (const char* rolling : {"cdt", "epsd"}) {
    auto doc = test::minimal_scenario();
    doc["interactions"][0]["rolling_friction"] = 0.3;
    doc["interactions"][1]["rolling_friction"] = 0.2;
    doc["contact"]["params"] = {{"rolling_model", rolling}};
    doc["particles"]["inline"] = {
        sphere(Vec3(0, 0, 1e-3 - 4e-6), 1e-3, Vec3(1e-2, 0, -1e-3), Vec3(0, 20, 0)),
        sphere(Vec3(1.995e-3, 0.1e-3, 1e-3), 1e-3, Vec3(-2e-2, 5e-3, 0), Vec3(10, 0, -5)),
        sphere(Vec3(0.9e-3, 1.7e-3, 1.1e-3), 1e-3, Vec3(0, -1e-2, 0), Vec3(-3, 4, 0))};
    doc["geometry"] = {{{"name", "plate"},
                        {"model", "plane"},
                        {"material", "plate"},
                        {"params", {{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}}}};
    doc["time_step"] = {{"mode", "fixed"}, {"value", 1e-8}};
    list.emplace_back(std::string("hertz_mindlin_") + rolling, doc);
  }
  // Bonds: the cluster bonded by each built-in bond law (breakage off, damping on for the beam).
  for (const char* model : {"timoshenko_beam", "parallel_bond"}) {
    Json params = {{"breakage", false}};
    if (std::string(model) == "timoshenko_beam")
      params["damping"] = {{"type", "stiffness_proportional"}, {"ratio", 0.1}};
    auto doc = test::bonded_scenario(cluster(), 1.2, params, model);
    doc["time_step"] = {{"mode", "fixed"}, {"value", 2e-9}};
    list.emplace_back(model, doc);
  }
  return list;
}

Json loads_after(const Json& doc, int steps) {
  auto sim = test::build(doc);
  for (int n = 0; n < steps; ++n) sim->step();
  Json out = {{"force", Json::array()}, {"torque", Json::array()}};
  for (std::size_t i = 0; i < sim->particles.size(); ++i) {
    const Vec3& f = sim->particles.force[i];
    const Vec3& t = sim->particles.torque[i];
    out["force"].push_back({f.x(), f.y(), f.z()});
    out["torque"].push_back({t.x(), t.y(), t.z()});
  }
  return out;
}

}  // namespace

TEST_CASE("Golden loads of every built-in plugin", "[golden]") {
  Json computed = Json::object();
  for (const auto& [name, doc] : cases()) computed[name] = loads_after(doc, 25);
  if (const char* env = std::getenv("PELLETDEM_REGENERATE_GOLDEN");
      env && std::string(env) == "1") {
    std::ofstream(kGolden) << computed.dump(1, ' ', true) << '\n';
    WARN("regenerated " << kGolden.string());
    return;
  }
  std::ifstream in(kGolden);
  REQUIRE(in.good());
  const Json golden = Json::parse(in);
  REQUIRE(golden.size() == computed.size());
  for (const auto& [name, loads] : computed.items()) {
    INFO("case " << name);
    REQUIRE(golden.contains(name));
    for (const char* kind : {"force", "torque"}) {
      const Json& want = golden[name][kind];
      const Json& got = loads[kind];
      REQUIRE(want.size() == got.size());
      double scale = 0.0;
      for (const auto& row : want)
        for (const auto& v : row) scale = std::max(scale, std::abs(v.get<double>()));
      REQUIRE(scale > 0.0);
      for (std::size_t i = 0; i < want.size(); ++i) {
        for (std::size_t a = 0; a < 3; ++a) {
          INFO(kind << " on particle " << i << ", component " << a);
          CHECK(std::abs(got[i][a].get<double>() - want[i][a].get<double>()) <= 1e-12 * scale);
        }
      }
    }
  }
}
