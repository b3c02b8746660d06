// SPDX-License-Identifier: MIT
#pragma once
/// Scenario loading: JSON → schema validation (scenario schema, then each
/// plugin's own parameter schema) → defaults → semantic checks → Simulation.
/// Everything that can be wrong with the input is found before a step runs.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "pelletdem/plugin_registry.hpp"
#include "pelletdem/run.hpp"

namespace pelletdem {

struct Scenario {
  nlohmann::json document;         ///< validated, defaults filled
  std::filesystem::path base_dir;  ///< relative paths in the scenario resolve against this
  std::string name() const { return document.at("name").get<std::string>(); }
};

/// The scenario schema (schemas/scenario.schema.json, embedded at build time).
const nlohmann::json& scenario_schema();

/// Reads and validates a scenario file; loads the plugins it names into `registry`.
Scenario load_scenario_file(const std::filesystem::path& file, PluginRegistry& registry);
/// Validates an in-memory document (tests, generated scenarios).
Scenario load_scenario(nlohmann::json document, const std::filesystem::path& base_dir,
                       PluginRegistry& registry);

/// Makes the run: the simulation (particles, materials, models, geometry, time step) and the
/// protocol that drives it, which places its plates in the simulation. Throws InputError.
Run build_run(const Scenario& scenario, const PluginRegistry& registry);
/// The simulation of build_run alone (its plates stay where the protocol placed them).
std::unique_ptr<Simulation> build_simulation(const Scenario& scenario,
                                             const PluginRegistry& registry);

}  // namespace pelletdem
