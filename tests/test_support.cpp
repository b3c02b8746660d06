// SPDX-License-Identifier: MIT
#include "test_support.hpp"

#include <unistd.h>

#include <cstdlib>
#include <pelletdem/error.hpp>
#include <pelletdem/random.hpp>
#include <system_error>
#include <vector>

namespace pelletdem::test {

PluginRegistry& builtin_registry() {
  static PluginRegistry registry;
  static const bool loaded = (registry.load_directory(PluginRegistry::builtin_directory()), true);
  (void)loaded;
  return registry;
}

std::vector<std::string> plugin_names(PluginKind kind) {
  std::vector<std::string> names;
  for (const auto& info : builtin_registry().plugins()) {
    if (info.kind == kind) names.push_back(info.name);
  }
  return names;
}

nlohmann::json sphere(const Vec3& x, double r, const Vec3& v, const Vec3& w, bool kinematic) {
  return {{"position", {x.x(), x.y(), x.z()}},
          {"radius", r},
          {"velocity", {v.x(), v.y(), v.z()}},
          {"angular_velocity", {w.x(), w.y(), w.z()}},
          {"kinematic", kinematic}};
}

nlohmann::json jittered_cube(int side, double spacing, double r, Rng& rng,
                             const std::function<Vec3(const Vec3&)>& velocity) {
  nlohmann::json spheres = nlohmann::json::array();
  for (int k = 0; k < side * side * side; ++k) {
    const Vec3 pos = spacing * Vec3(k % side, (k / side) % side, k / (side * side)) +
                     1e-5 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    spheres.push_back(sphere(pos, r, velocity(pos)));
  }
  return spheres;
}

nlohmann::json minimal_scenario() {
  return nlohmann::json::parse(R"({
    "name": "minimal",
    "materials": {
      "grain": {"youngs_modulus": 15e9, "poisson_ratio": 0.25, "density": 2500},
      "plate": {"youngs_modulus": 7.6e9, "poisson_ratio": 0.3, "density": 7850}
    },
    "interactions": [
      {"materials": ["grain", "grain"], "friction": 0.5, "rolling_friction": 0.0, "restitution": 0.5},
      {"materials": ["grain", "plate"], "friction": 0.5, "rolling_friction": 0.0, "restitution": 0.5}
    ],
    "particles": {"material": "grain", "inline": [
      {"position": [0, 0, 0], "radius": 1e-3},
      {"position": [3e-3, 0, 0], "radius": 1e-3}
    ]},
    "contact": {"model": "hertz_mindlin"},
    "stop": {"max_steps": 10}
  })");
}

nlohmann::json bonded_scenario(const nlohmann::json& spheres, double crm,
                               const nlohmann::json& params, const std::string& model) {
  auto doc = minimal_scenario();
  doc["particles"]["inline"] = spheres;
  nlohmann::json p = {{"youngs_modulus", 0.55e9}, {"poisson_ratio", 0.3}, {"breakage", false}};
  for (const auto& [k, v] : params.items()) p[k] = v;
  doc["bond"] = {{"model", model}, {"contact_radius_multiplier", crm}, {"params", p}};
  doc["interactions"][0]["rolling_friction"] = 0.0;
  return doc;
}

void add_steel_plates(nlohmann::json& doc) {
  doc["materials"]["steel"] = {
      {"youngs_modulus", 7.6e9}, {"poisson_ratio", 0.3}, {"density", 7850}};
  doc["interactions"].push_back({{"materials", {"grain", "steel"}},
                                 {"friction", 1.0},
                                 {"rolling_friction", 0.0},
                                 {"restitution", 1e-4}});
}

std::unique_ptr<Simulation> build(const nlohmann::json& doc) {
  auto scenario = load_scenario(doc, ".", builtin_registry());
  return build_simulation(scenario, builtin_registry());
}

namespace {
std::vector<std::filesystem::path>& scratch_dirs() {
  static std::vector<std::filesystem::path> dirs;
  return dirs;
}
}  // namespace

std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  if (scratch_dirs().empty() && std::getenv("PELLETDEM_KEEP_TEST_DIRS") == nullptr) {
    // Removed when the test process ends, so runs do not pile up copies under /tmp
    // (PELLETDEM_KEEP_TEST_DIRS=1 keeps them for a look at a failure).
    std::atexit([] {
      std::error_code ignored;
      for (const auto& d : scratch_dirs()) std::filesystem::remove_all(d, ignored);
    });
  }
  scratch_dirs().push_back(dir);
  return dir;
}

ParticleStore random_spheres(std::size_t n, std::uint64_t seed, const Vec3& box, double r_min,
                             double r_max) {
  Rng rng(seed);
  ParticleStore p;
  for (std::size_t i = 0; i < n; ++i) {
    ParticleInit init;
    init.position = Vec3(rng.uniform(0, box.x()), rng.uniform(0, box.y()), rng.uniform(0, box.z()));
    init.radius = rng.uniform(r_min, r_max);
    p.add(init, 1000.0);
  }
  return p;
}

std::string input_error_pointer(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.pointer();
  }
  return "<no error>";
}

}  // namespace pelletdem::test
