// SPDX-License-Identifier: MIT
#include "pelletdem/scenario.hpp"

#include <algorithm>
#include <set>

#include "pelletdem/error.hpp"
#include "pelletdem/json_file.hpp"
#include "pelletdem/safe_text.hpp"
#include "pelletdem/schema_validation.hpp"

extern const char pelletdem_schema_scenario[];

namespace pelletdem {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

/// Validates `/…/params` of a model reference against the plugin's schema and fills defaults.
void validate_model(Json& ref, PluginKind kind, const std::string& pointer,
                    const PluginRegistry& registry) {
  const std::string name = ref.at("model").get<std::string>();
  const PluginInfo* info = registry.find(kind, name);
  if (!info) {
    throw InputError(pointer + "/model", std::string("unknown ") + to_string(kind) + " model '" +
                                             name + "' (loaded: " + registry.names(kind) + ")");
  }
  if (!ref.contains("params")) ref["params"] = Json::object();
  const Json schema = parse_schema_text(info->parameter_schema.c_str(), name);
  validate_against_schema(schema, ref["params"], pointer + "/params");
  apply_schema_defaults(schema, ref["params"]);
}

/// Each plugin's `params` against the plugin's own schema, with its defaults filled into the
/// document (the resolved scenario.json carries them).
void validate_plugin_parameters(Json& doc, const PluginRegistry& registry) {
  if (doc["particles"].contains("generator"))
    validate_model(doc["particles"]["generator"], PluginKind::packing, "/particles/generator",
                   registry);
  validate_model(doc["contact"], PluginKind::contact, "/contact", registry);
  if (!doc["bond"].is_null() && doc["bond"].contains("model") && doc["bond"]["model"].is_string())
    validate_model(doc["bond"], PluginKind::bond, "/bond", registry);
  for (std::size_t k = 0; k < doc["geometry"].size(); ++k)
    validate_model(doc["geometry"][k], PluginKind::geometry, "/geometry/" + std::to_string(k),
                   registry);
}

// The cross-field rules, one named check each, on the typed definition.

void check_material_names(const ScenarioDefinition& def) {
  for (const MaterialDefinition& m : def.materials) {
    if (m.name.empty()) throw InputError("/materials", "material names must not be empty");
  }
}

bool has_material(const ScenarioDefinition& def, const std::string& name) {
  return std::any_of(def.materials.begin(), def.materials.end(),
                     [&](const MaterialDefinition& m) { return m.name == name; });
}

void require_material(const ScenarioDefinition& def, const std::string& name,
                      const std::string& pointer) {
  if (!has_material(def, name))
    throw InputError(pointer, "unknown material '" + name + "' (define it under /materials)");
}

/// Every material named by particles, geometry, plates and interactions is defined.
void check_material_references(const ScenarioDefinition& def) {
  require_material(def, def.particles.material, "/particles/material");
  if (const auto* list = def.particles.inline_particles()) {
    for (std::size_t k = 0; k < list->size(); ++k) {
      if ((*list)[k].material)
        require_material(def, *(*list)[k].material,
                         "/particles/inline/" + std::to_string(k) + "/material");
    }
  }
  for (std::size_t k = 0; k < def.geometry.size(); ++k)
    require_material(def, def.geometry[k].material, "/geometry/" + std::to_string(k) + "/material");
  if (def.protocol.compression)
    require_material(def, def.protocol.compression->plate_material, "/protocol/plate_material");
  if (def.protocol.impact)
    require_material(def, def.protocol.impact->plate_material, "/protocol/plate_material");
  for (std::size_t k = 0; k < def.interactions.size(); ++k) {
    const std::string ptr = "/interactions/" + std::to_string(k) + "/materials";
    require_material(def, def.interactions[k].first, ptr + "/0");
    require_material(def, def.interactions[k].second, ptr + "/1");
  }
}

void check_packing_file(const ScenarioDefinition& def, const fs::path& base_dir) {
  if (const PackingFileSource* file = def.particles.file()) {
    const fs::path path = base_dir / file->path;
    if (!fs::is_regular_file(path))
      throw InputError("/particles/file/path", "file not found: " + path.string());
  }
}

/// A target mass sets the density of /particles/material, so every particle must use it.
void check_target_mass(const ScenarioDefinition& def) {
  const auto* list = def.particles.inline_particles();
  if (!def.particles.target_mass || !list) return;
  for (const InlineParticle& p : *list) {
    if (p.material && *p.material != def.particles.material)
      throw InputError("/particles/target_mass", "needs every particle to use /particles/material");
  }
}

void check_geometry_names(const ScenarioDefinition& def) {
  std::set<std::string> names;
  for (std::size_t k = 0; k < def.geometry.size(); ++k) {
    if (!names.insert(def.geometry[k].name).second) {
      throw InputError("/geometry/" + std::to_string(k) + "/name",
                       "duplicate geometry name '" + def.geometry[k].name + "'");
    }
  }
}

/// Each pair of materials that can touch has exactly one interaction.
void check_interactions(const ScenarioDefinition& def) {
  std::set<std::pair<std::string, std::string>> defined;
  for (std::size_t k = 0; k < def.interactions.size(); ++k) {
    const InteractionDefinition& it = def.interactions[k];
    if (!defined.insert(std::minmax(it.first, it.second)).second) {
      throw InputError("/interactions/" + std::to_string(k) + "/materials",
                       "duplicate interaction between '" + it.first + "' and '" + it.second + "'");
    }
  }
  std::set<std::string> particle_materials{def.particles.material};
  if (const auto* list = def.particles.inline_particles()) {
    for (const InlineParticle& p : *list)
      if (p.material) particle_materials.insert(*p.material);
  }
  std::set<std::string> geometry_materials;
  for (const GeometryDefinition& g : def.geometry) geometry_materials.insert(g.material);
  if (def.protocol.compression) geometry_materials.insert(def.protocol.compression->plate_material);
  if (def.protocol.impact) geometry_materials.insert(def.protocol.impact->plate_material);
  const auto require_pair = [&](const std::string& a, const std::string& b) {
    if (!defined.count(std::minmax(a, b))) {
      throw InputError("/interactions",
                       "missing interaction between materials '" + a + "' and '" + b + "'");
    }
  };
  for (const auto& a : particle_materials) {
    for (const auto& b : particle_materials) require_pair(a, b);
    for (const auto& g : geometry_materials) require_pair(a, g);
  }
}

void check_domain_corners(const ScenarioDefinition& def) {
  if (def.domain.min && !((def.domain.min->array() < def.domain.max->array()).all()))
    throw InputError("/domain/max", "must exceed /domain/min in every component");
}

void check_definition(const ScenarioDefinition& def, const fs::path& base_dir) {
  require_safe_name(def.name, "/name");  // it names the output directory
  check_material_names(def);
  check_material_references(def);
  check_packing_file(def, base_dir);
  check_target_mass(def);
  check_geometry_names(def);
  check_interactions(def);
  check_domain_corners(def);
}

}  // namespace

const Json& scenario_schema() {
  static const Json schema = parse_schema_text(pelletdem_schema_scenario, "scenario");
  return schema;
}

Scenario load_scenario(Json document, const fs::path& base_dir, PluginRegistry& registry) {
  validate_against_schema(scenario_schema(), document);
  apply_schema_defaults(scenario_schema(), document);
  for (std::size_t k = 0; k < document["plugins"].size(); ++k) {
    const fs::path file = base_dir / document["plugins"][k].get<std::string>();
    try {
      registry.load_file(file);
    } catch (const PluginError& e) {
      throw InputError("/plugins/" + std::to_string(k), e.what());
    }
  }
  validate_plugin_parameters(document, registry);
  ScenarioDefinition definition = read_scenario_definition(document);
  check_definition(definition, base_dir);
  return Scenario{std::move(document), base_dir, std::move(definition)};
}

Scenario load_scenario_file(const fs::path& file, PluginRegistry& registry) {
  Json doc = read_json_file(file);
  return load_scenario(std::move(doc), fs::absolute(file).parent_path(), registry);
}

}  // namespace pelletdem
