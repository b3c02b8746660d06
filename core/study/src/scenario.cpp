// SPDX-License-Identifier: MIT
#include "pelletdem/scenario.hpp"

#include <algorithm>
#include <fstream>
#include <numeric>
#include <set>

#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"
#include "pelletdem/json_file.hpp"
#include "pelletdem/neighbor_list.hpp"
#include "pelletdem/packing_csv.hpp"
#include "pelletdem/packing_generator.hpp"
#include "pelletdem/safe_text.hpp"
#include "pelletdem/schema_validation.hpp"
#include "pelletdem/spatial_order.hpp"
#include "pelletdem/timestep.hpp"

extern const char pelletdem_schema_scenario[];

namespace pelletdem {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

Vec3 to_vec3(const Json& a) {
  return Vec3(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
}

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

void require_material(const Json& doc, const std::string& name, const std::string& pointer) {
  if (!doc.at("materials").contains(name)) {
    throw InputError(pointer, "unknown material '" + name + "' (define it under /materials)");
  }
}

/// Runs a plugin's configure(), adding the scenario pointer to the plugin's own InputError.
template <class Fn>
void configure_with_pointer(const std::string& pointer, Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    throw InputError(pointer + e.pointer(), e.rule());
  }
}

void check_semantics(Json& doc, const fs::path& base_dir, PluginRegistry& registry) {
  require_safe_name(doc["name"].get<std::string>(), "/name");  // it names the output directory
  for (const auto& [name, m] : doc["materials"].items()) {
    if (name.empty()) throw InputError("/materials", "material names must not be empty");
  }
  Json& particles = doc["particles"];
  const int sources = static_cast<int>(particles.contains("inline")) +
                      static_cast<int>(particles.contains("file")) +
                      static_cast<int>(particles.contains("generator"));
  if (sources != 1)
    throw InputError("/particles", "exactly one of 'inline', 'file', 'generator' is required");
  require_material(doc, particles.at("material").get<std::string>(), "/particles/material");

  std::set<std::string> particle_materials{particles.at("material").get<std::string>()};
  if (particles.contains("inline")) {
    for (std::size_t k = 0; k < particles["inline"].size(); ++k) {
      const Json& p = particles["inline"][k];
      if (p.contains("material")) {
        const std::string ptr = "/particles/inline/" + std::to_string(k) + "/material";
        require_material(doc, p["material"].get<std::string>(), ptr);
        particle_materials.insert(p["material"].get<std::string>());
      }
    }
  }
  if (particles.contains("file")) {
    const fs::path path = base_dir / particles["file"]["path"].get<std::string>();
    if (!fs::is_regular_file(path))
      throw InputError("/particles/file/path", "file not found: " + path.string());
  }
  if (particles.contains("generator")) {
    validate_model(particles["generator"], PluginKind::packing, "/particles/generator", registry);
  }

  validate_model(doc["contact"], PluginKind::contact, "/contact", registry);
  if (!doc["bond"].is_null()) {
    if (!doc["bond"].contains("model") || !doc["bond"]["model"].is_string()) {
      throw InputError("/bond/model", "is required (a bond model name) unless /bond is null");
    }
    validate_model(doc["bond"], PluginKind::bond, "/bond", registry);
    if (doc["bond"].contains("contact_radius_multiplier") &&
        doc["bond"].contains("target_coordination_number")) {
      throw InputError(
          "/bond/target_coordination_number",
          "give either contact_radius_multiplier or target_coordination_number, not both");
    }
  }

  std::set<std::string> geometry_names;
  std::set<std::string> geometry_materials;
  for (std::size_t k = 0; k < doc["geometry"].size(); ++k) {
    Json& g = doc["geometry"][k];
    const std::string ptr = "/geometry/" + std::to_string(k);
    if (!geometry_names.insert(g["name"].get<std::string>()).second) {
      throw InputError(ptr + "/name",
                       "duplicate geometry name '" + g["name"].get<std::string>() + "'");
    }
    require_material(doc, g["material"].get<std::string>(), ptr + "/material");
    geometry_materials.insert(g["material"].get<std::string>());
    validate_model(g, PluginKind::geometry, ptr, registry);
  }

  const Json& protocol = doc["protocol"];
  if (protocol["type"] != "free") {
    if (!protocol.contains("plate_material")) {
      throw InputError("/protocol/plate_material", "is required for a compression protocol");
    }
    require_material(doc, protocol["plate_material"].get<std::string>(),
                     "/protocol/plate_material");
    geometry_materials.insert(protocol["plate_material"].get<std::string>());
  }

  std::set<std::pair<std::string, std::string>> defined;
  for (std::size_t k = 0; k < doc["interactions"].size(); ++k) {
    const Json& m = doc["interactions"][k]["materials"];
    const std::string a = m[0].get<std::string>(), b = m[1].get<std::string>();
    const std::string ptr = "/interactions/" + std::to_string(k) + "/materials";
    require_material(doc, a, ptr + "/0");
    require_material(doc, b, ptr + "/1");
    if (!defined.insert(std::minmax(a, b)).second) {
      throw InputError(ptr, "duplicate interaction between '" + a + "' and '" + b + "'");
    }
  }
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

  const Json& ts = doc["time_step"];
  if (ts["mode"] == "fixed" && !ts.contains("value")) {
    throw InputError("/time_step/value", "is required when /time_step/mode is 'fixed'");
  }
  if (ts["mode"] == "auto" && ts.contains("value")) {
    throw InputError("/time_step/value", "only allowed when /time_step/mode is 'fixed'");
  }
  if (doc.contains("domain")) {
    const Json& d = doc["domain"];
    if (d.contains("min") != d.contains("max")) {
      throw InputError(d.contains("min") ? "/domain/max" : "/domain/min",
                       "is required with the other corner");
    }
    if (d.contains("min")) {
      const Vec3 lo = to_vec3(d["min"]), hi = to_vec3(d["max"]);
      if (!((lo.array() < hi.array()).all()))
        throw InputError("/domain/max", "must exceed /domain/min in every component");
    }
  }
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
  check_semantics(document, base_dir, registry);
  return Scenario{std::move(document), base_dir};
}

Scenario load_scenario_file(const fs::path& file, PluginRegistry& registry) {
  Json doc = read_json_file(file);
  return load_scenario(std::move(doc), fs::absolute(file).parent_path(), registry);
}

Run build_run(const Scenario& scenario, const PluginRegistry& registry) {
  const Json& doc = scenario.document;
  auto sim = std::make_unique<Simulation>();

  for (const auto& [name, m] : doc["materials"].items()) {
    sim->materials.add(Material{name, m["youngs_modulus"].get<double>(),
                                m["poisson_ratio"].get<double>(), m["density"].get<double>()});
  }
  const auto material_index = [&](const Json& name) {
    return *sim->materials.find(name.get<std::string>());
  };
  for (const auto& it : doc["interactions"]) {
    sim->materials.set_interaction(
        material_index(it["materials"][0]), material_index(it["materials"][1]),
        InteractionProperties{it["friction"].get<double>(), it["rolling_friction"].get<double>(),
                              it["restitution"].get<double>()});
  }

  // Particles.
  const Json& pj = doc["particles"];
  const Index default_material = material_index(pj["material"]);
  std::vector<ParticleInit> inits;
  std::vector<std::size_t> order;  // storage order of the inputs (spatial for files, generators)
  std::vector<std::uint64_t> file_ids;  // a packing file's id column (empty: none)
  if (pj.contains("inline")) {
    const auto& list = pj["inline"];
    for (std::size_t k = 0; k < list.size(); ++k) {
      const auto& p = list[k];
      if (p.contains("applied_force")) {
        sim->applied_force.resize(list.size(), Vec3::Zero());
        sim->applied_force[k] = to_vec3(p["applied_force"]);
      }
      if (p.contains("applied_torque")) {
        sim->applied_torque.resize(list.size(), Vec3::Zero());
        sim->applied_torque[k] = to_vec3(p["applied_torque"]);
      }
      ParticleInit init;
      init.position = to_vec3(p["position"]);
      init.radius = p["radius"].get<double>();
      init.velocity = to_vec3(p["velocity"]);
      init.angular_velocity = to_vec3(p["angular_velocity"]);
      init.kinematic = p["kinematic"].get<bool>();
      init.material = p.contains("material") ? material_index(p["material"]) : default_material;
      inits.push_back(init);
    }
  } else {
    std::vector<Sphere> spheres;
    if (pj.contains("file")) {
      std::optional<double> tol;
      if (pj["file"].contains("overlap_tolerance"))
        tol = pj["file"]["overlap_tolerance"].get<double>();
      spheres = read_packing_csv(scenario.base_dir / pj["file"]["path"].get<std::string>(),
                                 "/particles/file/path", tol, &file_ids);
    } else {
      auto gen = registry.create<PackingGenerator>(pj["generator"]["model"].get<std::string>());
      configure_with_pointer("/particles/generator/params",
                             [&] { gen->configure(pj["generator"]["params"]); });
      spheres = gen->generate(pj.value("packing_seed", doc["seed"].get<std::uint64_t>()));
      if (spheres.empty())
        throw InputError("/particles/generator", "the generator produced no spheres");
    }
    for (const auto& s : spheres)
      inits.push_back(
          ParticleInit{s.position, s.radius, Vec3::Zero(), Vec3::Zero(), default_material, false});
    if (pj["spatial_order"].get<bool>()) {
      std::vector<Vec3> positions;
      double r_max = 0.0;
      for (const auto& s : spheres) {
        positions.push_back(s.position);
        r_max = std::max(r_max, s.radius);
      }
      order = spatial_order(positions, 2.0 * r_max);
    }
  }
  if (order.empty()) {
    order.resize(inits.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
  }
  if (pj.contains("target_mass")) {
    // Density from the packing's actual solid volume, so the pellet has the target mass (spec
    // §5.6).
    double volume = 0.0;
    for (const auto& init : inits) {
      if (init.material != default_material) {
        throw InputError("/particles/target_mass",
                         "needs every particle to use /particles/material");
      }
      volume += 4.0 / 3.0 * kPi * init.radius * init.radius * init.radius;
    }
    sim->materials.set_density(default_material, pj["target_mass"].get<double>() / volume);
  }
  sim->particles.reserve(inits.size());
  for (const std::size_t k : order) {
    sim->particles.add(inits[k], sim->materials[inits[k].material].density);
    // The stable id: the packing file's id column if it has one, else the input order.
    sim->particles.id.back() = file_ids.empty() ? k : file_ids[k];
  }

  // Models and geometry.
  sim->contact_info =
      *registry.find(PluginKind::contact, doc["contact"]["model"].get<std::string>());
  sim->contact_model = registry.create<ContactModel>(sim->contact_info.name);
  configure_with_pointer("/contact/params",
                         [&] { sim->contact_model->configure(doc["contact"]["params"]); });
  for (std::size_t k = 0; k < doc["geometry"].size(); ++k) {
    const Json& g = doc["geometry"][k];
    GeometryEntry entry;
    entry.name = g["name"].get<std::string>();
    entry.info = *registry.find(PluginKind::geometry, g["model"].get<std::string>());
    entry.material = material_index(g["material"]);
    entry.object = registry.create<Geometry>(entry.info.name);
    configure_with_pointer("/geometry/" + std::to_string(k) + "/params",
                           [&] { entry.object->configure(g["params"]); });
    sim->geometry.push_back(std::move(entry));
  }
  sim->seed = doc["seed"].get<std::uint64_t>();
  sim->local_damping = doc["damping"]["local_nonviscous"].get<double>();
  if (!doc["bond"].is_null()) {
    const Json& b = doc["bond"];
    sim->bond_info = *registry.find(PluginKind::bond, b["model"].get<std::string>());
    sim->bond_model = registry.create<BondModel>(sim->bond_info.name);
    configure_with_pointer("/bond/params", [&] { sim->bond_model->configure(b["params"]); });
    sim->bond_creation.contact_radius_multiplier = b.value("contact_radius_multiplier", 1.0);
    sim->bond_creation.target_coordination_number = b.value("target_coordination_number", 0.0);
    sim->bond_creation.time = b["creation_time"].get<double>();
    sim->bond_creation.contact_while_bonded = b["contact_while_bonded"].get<bool>();
  }

  auto protocol = make_protocol(doc["protocol"], *sim);  // may add plates
  sim->gravity = to_vec3(doc["gravity"]);
  double r_min = sim->particles.radius[0];
  for (double r : sim->particles.radius) r_min = std::min(r_min, r);
  sim->neighbors.set_skin(doc["neighbor"]["skin_fraction"].get<double>() * r_min);

  // Time step (docs/theory.md §1.3).
  const Json& ts = doc["time_step"];
  const double dt_rayleigh = rayleigh_timestep(sim->particles, sim->materials);
  sim->fixed_dt = ts["mode"] == "fixed";
  sim->bond_fraction = ts["bond_fraction"].get<double>();
  sim->contact_fraction = ts["contact_fraction"].get<double>();
  if (sim->fixed_dt) {
    sim->dt = ts["value"].get<double>();
    if (sim->dt > dt_rayleigh) {
      throw InputError("/time_step/value",
                       "time step " + format_number(sim->dt) + " s exceeds the stable limit " +
                           format_number(dt_rayleigh) + " s (Rayleigh time step, paper Eq. 20)");
    }
  } else {
    sim->dt = ts["rayleigh_fraction"].get<double>() * dt_rayleigh;
  }
  // Bonds formed at t = 0 enter the time step now (auto: reduced; fixed: refused if too large).
  if (sim->bond_model && sim->bond_creation.time <= 0.0) {
    try {
      sim->create_bonds();
    } catch (const RunError& e) {
      const bool cn = sim->bond_creation.target_coordination_number > 0.0 && sim->bonds.size() == 0;
      throw InputError(cn ? "/bond/target_coordination_number" : "/time_step/value", e.cause());
    }
  }

  // Domain: given, or the initial extent of particles and geometry anchors enlarged by its size on
  // every side.
  sim->remove_escaped = doc.contains("domain") && doc["domain"]["on_exit"] == "remove";
  if (doc.contains("domain") && doc["domain"].contains("min")) {
    sim->domain_min = to_vec3(doc["domain"]["min"]);
    sim->domain_max = to_vec3(doc["domain"]["max"]);
  } else {
    Vec3 lo = sim->particles.position[0], hi = lo;
    double r_max = 0.0;
    for (std::size_t i = 0; i < sim->particles.size(); ++i) {
      lo = lo.cwiseMin(sim->particles.position[i]);
      hi = hi.cwiseMax(sim->particles.position[i]);
      r_max = std::max(r_max, sim->particles.radius[i]);
    }
    for (const auto& g : sim->geometry) {
      lo = lo.cwiseMin(g.anchor());
      hi = hi.cwiseMax(g.anchor());
    }
    const double size = std::max((hi - lo).maxCoeff(), 10.0 * r_max);
    sim->domain_min = lo - Vec3::Constant(size);
    sim->domain_max = hi + Vec3::Constant(size);
  }
  // Input problems that only show with the particles in place are input errors, not run errors.
  for (std::size_t i = 0; i < sim->particles.size(); ++i) {
    const Vec3& x = sim->particles.position[i];
    if ((x.array() < sim->domain_min.array()).any() ||
        (x.array() > sim->domain_max.array()).any()) {
      throw InputError("/domain", "particle " + std::to_string(i) + " at (" + format_number(x.x()) +
                                      ", " + format_number(x.y()) + ", " + format_number(x.z()) +
                                      ") m lies outside the domain");
    }
  }
  {
    NeighborList close;
    close.rebuild(sim->particles, {});
    for (std::size_t k = 0; k < close.size(); ++k) {
      const Index i = close.first[k], j = close.second[k];
      const double d = (sim->particles.position[j] - sim->particles.position[i]).norm();
      if (d <= 1e-9 * (sim->particles.radius[i] + sim->particles.radius[j])) {
        throw InputError("/particles", "particles " + std::to_string(i) + " and " +
                                           std::to_string(j) + " have coincident centres");
      }
    }
  }
  try {
    sim->initialize();
  } catch (const RunError& e) {
    // The initial loads are in place when the checks run: a fixed step above the contacts' bound
    // is the time step's fault, anything else the particles'.
    const bool step = sim->fixed_dt && sim->dt > sim->contact_timestep_limit();
    throw InputError(step ? "/time_step/value" : "/particles",
                     "initial state is invalid: " + e.cause());
  }
  return Run{std::move(sim), std::move(protocol)};
}

std::unique_ptr<Simulation> build_simulation(const Scenario& scenario,
                                             const PluginRegistry& registry) {
  return std::move(build_run(scenario, registry).simulation);
}

}  // namespace pelletdem
