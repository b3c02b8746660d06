// SPDX-License-Identifier: MIT
#include "pelletdem/packing_spec.hpp"

#include <fstream>

#include "pelletdem/error.hpp"
#include "pelletdem/json_file.hpp"
#include "pelletdem/packing_generator.hpp"
#include "pelletdem/safe_text.hpp"
#include "pelletdem/scenario.hpp"
#include "pelletdem/schema_validation.hpp"

extern const char pelletdem_schema_packing_spec[];

namespace pelletdem {
namespace {

using Json = nlohmann::json;

std::optional<CylinderContainer> container_of(const Json& params) {
  if (params.contains("diameter") && params.contains("length")) {
    return CylinderContainer{params["diameter"].get<double>(), params["length"].get<double>()};
  }
  return std::nullopt;
}

}  // namespace

PackingSpec load_packing_spec(const std::filesystem::path& file, PluginRegistry& registry) {
  Json doc = read_json_file(file);
  PackingSpec spec;
  if (doc.contains("particles")) {  // a scenario
    const Scenario scenario =
        load_scenario(doc, std::filesystem::absolute(file).parent_path(), registry);
    const ParticlesDefinition& p = scenario.definition.particles;
    if (!p.generator())
      throw InputError("/particles/generator", "is required to pack from a scenario");
    spec.name = scenario.name();
    spec.model = p.generator()->model;
    spec.params = p.generator()->params;
    spec.seed = p.packing_seed;
    spec.target_mass = p.target_mass;
  } else {
    static const Json schema = parse_schema_text(pelletdem_schema_packing_spec, "packing_spec");
    validate_against_schema(schema, doc);
    apply_schema_defaults(schema, doc);
    spec.name = doc.value("name", file.stem().string());
    if (doc.contains("name")) require_safe_name(spec.name, "/name");  // it names the output
    spec.model = doc["generator"]["model"].get<std::string>();
    const PluginInfo* info = registry.find(PluginKind::packing, spec.model);
    if (!info) {
      throw InputError("/generator/model", "unknown packing model '" + spec.model + "' (loaded: " +
                                               registry.names(PluginKind::packing) + ")");
    }
    spec.params = doc["generator"]["params"];
    const Json plugin_schema = parse_schema_text(info->parameter_schema.c_str(), spec.model);
    validate_against_schema(plugin_schema, spec.params, "/generator/params");
    apply_schema_defaults(plugin_schema, spec.params);
    spec.seed = doc["seed"].get<std::uint64_t>();
    if (doc.contains("target_mass")) spec.target_mass = doc["target_mass"].get<double>();
  }
  spec.container = container_of(spec.params);
  return spec;
}

std::vector<Sphere> generate_packing(const PackingSpec& spec, const PluginRegistry& registry) {
  auto generator = registry.create<PackingGenerator>(spec.model);
  try {
    generator->configure(spec.params);
  } catch (const InputError& e) {
    throw InputError("/generator/params" + e.pointer(), e.rule());
  }
  return generator->generate(spec.seed);
}

}  // namespace pelletdem
