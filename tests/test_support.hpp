// SPDX-License-Identifier: MIT
#pragma once
/// Shared helpers for the tests: a registry with the built-in plugins and a
/// minimal valid scenario document to modify.
#include <nlohmann/json.hpp>
#include <pelletdem/plugin_registry.hpp>
#include <pelletdem/scenario.hpp>

namespace pelletdem::test {

/// Registry holding the built-in plugins of this build tree (loaded once).
PluginRegistry& builtin_registry();

/// A small valid scenario: two spheres (r = 1 mm, E = 15 GPa, ν = 0.25, ρ = 2500),
/// Hertz–Mindlin, a plate material "plate" (E = 7.6 GPa, ν = 0.3), no geometry, 10 steps.
nlohmann::json minimal_scenario();

/// Validates and builds a simulation from a document.
std::unique_ptr<Simulation> build(const nlohmann::json& doc);

/// Inline sphere entry.
nlohmann::json sphere(const Vec3& x, double r, const Vec3& v = Vec3::Zero(), const Vec3& w = Vec3::Zero(),
                      bool kinematic = false);

}  // namespace pelletdem::test
