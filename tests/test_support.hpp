// SPDX-License-Identifier: MIT
#pragma once
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <vector>
/// Shared helpers for the tests: a registry with the built-in plugins and a
/// minimal valid scenario document to modify.
#include <nlohmann/json.hpp>
#include <pelletdem/plugin_registry.hpp>
#include <pelletdem/random.hpp>
#include <pelletdem/scenario.hpp>

namespace pelletdem::test {

/// Registry holding the built-in plugins of this build tree (loaded once).
PluginRegistry& builtin_registry();

/// Names of every plugin of `kind` in builtin_registry(), for tests run over each plugin.
std::vector<std::string> plugin_names(PluginKind kind);

/// A small valid scenario: two spheres (r = 1 mm, E = 15 GPa, ν = 0.25, ρ = 2500),
/// Hertz–Mindlin, a plate material "plate" (E = 7.6 GPa, ν = 0.3), no geometry, 10 steps.
nlohmann::json minimal_scenario();

/// Spheres bonded by the Timoshenko beam (docs/theory.md §8 defaults: E_b = 0.55 GPa, ν_b = 0.3,
/// f_s = 10/9, no damping, breakage off unless `params` says otherwise), gravity off.
nlohmann::json bonded_scenario(const nlohmann::json& spheres, double crm = 1.0001,
                               const nlohmann::json& params = nlohmann::json::object(),
                               const std::string& model = "timoshenko_beam");

/// Touching-chain constants of docs/theory.md §8: r = 0.2 mm, L = 0.4 mm, r_b = r.
struct TouchingChain {
  static constexpr double r = 0.2e-3;
  static constexpr double length = 0.4e-3;
  static constexpr double youngs = 0.55e9;
  static constexpr double poisson = 0.3;
  static double area() { return kPi * r * r; }
  static double inertia() { return 0.25 * kPi * r * r * r * r; }
  static double polar() { return 2.0 * inertia(); }
  static double shear_modulus() { return youngs / (2.0 * (1.0 + poisson)); }
  static double phi() {
    return 12.0 * youngs * inertia() * (10.0 / 9.0) / (shear_modulus() * area() * length * length);
  }
  static double mass() { return 2500.0 * 4.0 / 3.0 * kPi * r * r * r; }
  static double axial_stiffness() { return youngs * area() / length; }
};

/// Adds the paper's plate material "steel" and its interaction with "grain" (Table 2).
void add_steel_plates(nlohmann::json& doc);

/// Validates and builds a simulation from a document.
std::unique_ptr<Simulation> build(const nlohmann::json& doc);

/// A directory path in the system's temporary directory, `name` with this process's id
/// appended, so that two test runs at once (a release and a sanitizer build) do not share it;
/// removed when the process ends unless PELLETDEM_KEEP_TEST_DIRS is set.
std::filesystem::path scratch_dir(const std::string& name);

/// Whether two arrays hold the same bits (not merely equal values).
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  // memcmp may not be passed the null data() of an empty vector, even for zero bytes.
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// A spring's response checked step by step against its law: the elastic ramp while that is below
/// the limit, then the limit (a Coulomb-type cap). Worst relative errors over the steps; the
/// steps within 1e-9 of the limit, where either may hold, are not judged.
struct RampThenLimit {
  double worst_ramp = 0.0, worst_limit = 0.0;
  bool reached_limit = false;
  void add(double value, double ramp, double limit) {
    if (ramp < limit * (1.0 - 1e-9)) {
      worst_ramp = std::max(worst_ramp, std::abs(value - ramp) / ramp);
    } else if (ramp > limit * (1.0 + 1e-9)) {
      reached_limit = true;
      worst_limit = std::max(worst_limit, std::abs(value - limit) / limit);
    }
  }
};

/// Entry k of an xyz-interleaved array (the kernels' layout).
inline Vec3 vec3_at(const std::vector<double>& v, std::size_t k) {
  return Vec3(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
}

/// `n` spheres of density 1000 kg/m³ at seeded random positions in the box [0, box], radii
/// uniform in [r_min, r_max] (they may overlap).
ParticleStore random_spheres(std::size_t n, std::uint64_t seed, const Vec3& box, double r_min,
                             double r_max);

/// The pointer of the InputError that `f` throws, or "<no error>".
std::string input_error_pointer(const std::function<void()>& f);

/// Inline sphere entry.
nlohmann::json sphere(const Vec3& x, double r, const Vec3& v = Vec3::Zero(),
                      const Vec3& w = Vec3::Zero(), bool kinematic = false);

/// side³ inline spheres of radius r on a cubic lattice of `spacing` from the origin (x fastest),
/// each moved off its node by up to 1e-5 m per axis; `velocity(position)` gives each sphere its
/// velocity and is called after its jitter is drawn, so it may draw from `rng` too.
nlohmann::json jittered_cube(int side, double spacing, double r, Rng& rng,
                             const std::function<Vec3(const Vec3&)>& velocity);

}  // namespace pelletdem::test
