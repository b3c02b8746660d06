// SPDX-License-Identifier: MIT
#pragma once
/// What `pelletdem pack` generates: read from a packing specification
/// (schemas/packing_spec.schema.json) or from a scenario whose particles come
/// from a generator.
#include <filesystem>
#include <optional>

#include "pelletdem/packing_report.hpp"
#include "pelletdem/plugin_registry.hpp"

namespace pelletdem {

struct PackingSpec {
  std::string name;
  std::string model;
  nlohmann::json params;  ///< validated, defaults filled
  std::uint64_t seed = 1;
  std::optional<double> target_mass;           ///< kg
  std::optional<CylinderContainer> container;  ///< from params "diameter" and "length" when present
};

/// Throws InputError naming the JSON pointer.
PackingSpec load_packing_spec(const std::filesystem::path& file, PluginRegistry& registry);

/// Generates the spheres (plugin from the registry).
std::vector<Sphere> generate_packing(const PackingSpec& spec, const PluginRegistry& registry);

}  // namespace pelletdem
