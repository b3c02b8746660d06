// SPDX-License-Identifier: MIT
#pragma once
/// Scenario loading: JSON → schema validation (scenario schema, then each
/// plugin's own parameter schema) → defaults → typed definitions (scenario_definition.hpp) →
/// cross-field checks → Run. Everything that can be wrong with the input is found before a
/// step runs.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "pelletdem/plugin_registry.hpp"
#include "pelletdem/run.hpp"
#include "pelletdem/scenario_definition.hpp"

namespace pelletdem {

struct Scenario {
  nlohmann::json document;         ///< validated, defaults filled (written as scenario.json)
  std::filesystem::path base_dir;  ///< relative paths in the scenario resolve against this
  ScenarioDefinition definition;   ///< the document, read once; what everything else reads
  const std::string& name() const { return definition.name; }
};

/// The scenario schema (schemas/scenario.schema.json, embedded at build time).
const nlohmann::json& scenario_schema();

/// Reads and validates a scenario file; loads the plugins it names into `registry`.
Scenario load_scenario_file(const std::filesystem::path& file, PluginRegistry& registry);
/// Validates an in-memory document (tests, generated scenarios).
Scenario load_scenario(nlohmann::json document, const std::filesystem::path& base_dir,
                       PluginRegistry& registry);

/// Makes the run (scenario_build.cpp): the simulation (particles, materials, models, geometry,
/// time step, bonds formed at t = 0, domain) and the protocol that drives it, which places its
/// plates in the simulation. Throws InputError.
Run build_run(const Scenario& scenario, const PluginRegistry& registry);
/// The simulation of build_run alone (its plates stay where the protocol placed them).
std::unique_ptr<Simulation> build_simulation(const Scenario& scenario,
                                             const PluginRegistry& registry);

}  // namespace pelletdem
