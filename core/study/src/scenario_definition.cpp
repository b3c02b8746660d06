// SPDX-License-Identifier: MIT
#include "pelletdem/scenario_definition.hpp"

#include <cmath>

#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"

namespace pelletdem {
namespace {

using Json = nlohmann::json;

Vec3 vec3(const Json& a) {
  return Vec3(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
}

std::optional<double> optional_number(const Json& object, const char* key) {
  if (!object.contains(key)) return std::nullopt;
  return object[key].get<double>();
}

ModelReference model_reference(const Json& ref) {
  return ModelReference{ref.at("model").get<std::string>(), ref.value("params", Json::object())};
}

InlineParticle inline_particle(const Json& p) {
  InlineParticle particle;
  particle.position = vec3(p.at("position"));
  particle.radius = p.at("radius").get<double>();
  particle.velocity = vec3(p.at("velocity"));
  particle.angular_velocity = vec3(p.at("angular_velocity"));
  particle.kinematic = p.at("kinematic").get<bool>();
  if (p.contains("material")) particle.material = p["material"].get<std::string>();
  if (p.contains("applied_force")) particle.applied_force = vec3(p["applied_force"]);
  if (p.contains("applied_torque")) particle.applied_torque = vec3(p["applied_torque"]);
  return particle;
}

ParticlesDefinition particles(const Json& pj, std::uint64_t seed) {
  const int sources = static_cast<int>(pj.contains("inline")) +
                      static_cast<int>(pj.contains("file")) +
                      static_cast<int>(pj.contains("generator"));
  if (sources != 1)
    throw InputError("/particles", "exactly one of 'inline', 'file', 'generator' is required");
  ParticlesDefinition def;
  def.material = pj.at("material").get<std::string>();
  if (pj.contains("inline")) {
    std::vector<InlineParticle> list;
    for (const Json& p : pj["inline"]) list.push_back(inline_particle(p));
    def.source = std::move(list);
  } else if (pj.contains("file")) {
    const Json& file = pj["file"];
    def.source = PackingFileSource{
        file.at("path").get<std::string>(), optional_number(file, "overlap_tolerance"),
        file.at("format").get<std::string>(), file.at("length_unit_m").get<double>()};
  } else {
    def.source = model_reference(pj["generator"]);
  }
  def.packing_seed = pj.value("packing_seed", seed);
  def.target_mass = optional_number(pj, "target_mass");
  if (pj.contains("copies")) {
    if (def.inline_particles())
      throw InputError("/particles/copies",
                       "copies a file's or a generator's packing, not inline "
                       "spheres");
    const Json& c = pj["copies"];
    def.copies = c.at("count").get<std::uint64_t>();
    def.copies_min = vec3(c.at("min"));
    def.copies_max = vec3(c.at("max"));
    if (!(def.copies_max.array() > def.copies_min.array()).all())
      throw InputError("/particles/copies/max", "must exceed min in every coordinate");
  }
  def.spatial_order = pj.at("spatial_order").get<bool>();
  return def;
}

std::optional<BondDefinition> bond(const Json& b) {
  if (b.is_null()) return std::nullopt;
  if (!b.contains("model") || !b["model"].is_string())
    throw InputError("/bond/model", "is required (a bond model name) unless /bond is null");
  if (b.contains("contact_radius_multiplier") && b.contains("target_coordination_number")) {
    throw InputError(
        "/bond/target_coordination_number",
        "give either contact_radius_multiplier or target_coordination_number, not both");
  }
  BondDefinition def;
  def.model = model_reference(b);
  def.contact_radius_multiplier = optional_number(b, "contact_radius_multiplier");
  def.target_coordination_number = optional_number(b, "target_coordination_number");
  def.creation_time = b.at("creation_time").get<double>();
  def.contact_while_bonded = b.at("contact_while_bonded").get<bool>();
  def.bonds_from_file = b.at("bonds_from_file").get<bool>();
  if (def.bonds_from_file && (def.contact_radius_multiplier || def.target_coordination_number))
    throw InputError("/bond/bonds_from_file",
                     "the bonds come from the file: give no contact_radius_multiplier or "
                     "target_coordination_number with it");
  return def;
}

/// Keys of the impact protocol (no schema defaults: their defaults are ImpactSettings').
constexpr const char* kImpactKeys[] = {
    "impact_velocity",         "drop_height",  "orientation",
    "orientation_seed",        "gap",          "max_time",
    "separation_time",         "sample_every", "rest_energy_fraction",
    "broken_largest_fraction", "impacts",      "relaunch"};

ImpactSettings impact(const Json& j, std::uint64_t seed, const Vec3& gravity) {
  ImpactSettings s;
  s.plate_material = j.at("plate_material").get<std::string>();
  const bool speed = j.contains("impact_velocity"), drop = j.contains("drop_height");
  if (speed == drop)
    throw InputError("/protocol", "an impact needs exactly one of impact_velocity and drop_height");
  if (drop) {
    if (gravity.norm() == 0.0)
      throw InputError("/protocol/drop_height", "needs /gravity (a drop falls under gravity)");
    s.drop_height = j["drop_height"].get<double>();
    s.impact_speed = std::sqrt(2.0 * gravity.norm() * *s.drop_height);
  } else {
    s.impact_speed = j["impact_velocity"].get<double>();
  }
  const std::string orientation = j.value("orientation", "axial");
  s.orientation = orientation == "lateral"  ? ImpactOrientation::lateral
                  : orientation == "random" ? ImpactOrientation::random
                                            : ImpactOrientation::axial;
  s.orientation_seed = j.value("orientation_seed", seed);
  s.gap = j.value("gap", s.gap);
  s.max_time = j.value("max_time", s.max_time);
  s.separation_time = j.value("separation_time", s.separation_time);
  s.sample_every = j.value("sample_every", s.sample_every);
  s.rest_energy_fraction = j.value("rest_energy_fraction", s.rest_energy_fraction);
  s.broken_largest_fraction = j.value("broken_largest_fraction", s.broken_largest_fraction);
  s.impacts = j.value("impacts", s.impacts);
  s.relaunch_all_above_sieve = j.value("relaunch", "largest") == "above_sieve";
  if (drop && *s.drop_height <= s.gap)
    throw InputError("/protocol/drop_height",
                     "must exceed /protocol/gap (" + format_number(s.gap) + " m)");
  return s;
}

ProtocolDefinition protocol(const Json& j, std::uint64_t seed, const Vec3& gravity) {
  ProtocolDefinition def;
  const std::string type = j.at("type").get<std::string>();
  if (type != "impact") {
    for (const char* key : kImpactKeys)
      if (j.contains(key))
        throw InputError(std::string("/protocol/") + key, "is a key of the impact protocol only");
  }
  if (type == "free") return def;
  if (!j.contains("plate_material"))
    throw InputError("/protocol/plate_material", "is required for a " + type + " protocol");
  if (type == "impact") {
    def.impact = impact(j, seed, gravity);
    return def;
  }
  CompressionSettings s;
  s.diametrical = j.at("type") == "diametrical";
  s.closing_speed = j.at("closing_speed").get<double>();
  s.each_plate = j.at("plate_speed_mode") == "each";
  s.plate_material = j.at("plate_material").get<std::string>();
  s.sample_every_closing = j.at("sample_every_closing").get<double>();
  s.drop_fraction = j.at("drop_fraction").get<double>();
  s.drop_samples = j.at("drop_samples").get<int>();
  s.min_failure_strain = j.at("min_failure_strain").get<double>();
  s.max_strain = j.at("max_strain").get<double>();
  s.pellet_diameter = j.at("pellet_diameter").get<double>();
  s.pellet_length = j.at("pellet_length").get<double>();
  def.compression = s;
  return def;
}

TimeStepDefinition time_step(const Json& ts) {
  TimeStepDefinition def;
  def.fixed = ts.at("mode") == "fixed";
  if (def.fixed && !ts.contains("value"))
    throw InputError("/time_step/value", "is required when /time_step/mode is 'fixed'");
  if (!def.fixed && ts.contains("value"))
    throw InputError("/time_step/value", "only allowed when /time_step/mode is 'fixed'");
  def.value = optional_number(ts, "value");
  def.rayleigh_fraction = ts.at("rayleigh_fraction").get<double>();
  def.bond_fraction = ts.at("bond_fraction").get<double>();
  def.contact_fraction = ts.at("contact_fraction").get<double>();
  return def;
}

DomainDefinition domain(const Json& doc) {
  DomainDefinition def;
  if (!doc.contains("domain")) return def;
  const Json& d = doc["domain"];
  if (d.contains("min") != d.contains("max")) {
    throw InputError(d.contains("min") ? "/domain/max" : "/domain/min",
                     "is required with the other corner");
  }
  if (d.contains("min")) {
    def.min = vec3(d["min"]);
    def.max = vec3(d["max"]);
  }
  def.remove_on_exit = d.at("on_exit") == "remove";
  return def;
}

StopDefinition stop(const Json& s) {
  StopDefinition def;
  if (s.contains("end_time")) def.end_time = s["end_time"].get<double>();
  if (s.contains("max_steps")) def.max_steps = s["max_steps"].get<double>();
  if (s.contains("max_wall_time")) def.max_wall_time = s["max_wall_time"].get<double>();
  return def;
}

}  // namespace

ScenarioDefinition read_scenario_definition(const Json& doc) {
  ScenarioDefinition def;
  def.name = doc.at("name").get<std::string>();
  def.seed = doc.at("seed").get<std::uint64_t>();
  for (const Json& p : doc.at("plugins")) def.plugins.emplace_back(p.get<std::string>());
  for (const auto& [name, m] : doc.at("materials").items()) {
    def.materials.push_back(MaterialDefinition{name, m.at("youngs_modulus").get<double>(),
                                               m.at("poisson_ratio").get<double>(),
                                               m.at("density").get<double>()});
  }
  for (const Json& it : doc.at("interactions")) {
    def.interactions.push_back(InteractionDefinition{
        it.at("materials").at(0).get<std::string>(), it["materials"].at(1).get<std::string>(),
        it.at("friction").get<double>(), it.at("rolling_friction").get<double>(),
        it.at("restitution").get<double>()});
  }
  def.particles = particles(doc.at("particles"), def.seed);
  def.contact = model_reference(doc.at("contact"));
  def.bond = bond(doc.at("bond"));
  def.local_damping = doc.at("damping").at("local_nonviscous").get<double>();
  for (const Json& g : doc.at("geometry")) {
    def.geometry.push_back(GeometryDefinition{
        g.at("name").get<std::string>(), g.at("material").get<std::string>(), model_reference(g)});
  }
  def.gravity = vec3(doc.at("gravity"));
  def.protocol = protocol(doc.at("protocol"), def.seed, def.gravity);
  def.time_step = time_step(doc.at("time_step"));
  def.neighbor_skin_fraction = doc.at("neighbor").at("skin_fraction").get<double>();
  def.domain = domain(doc);
  def.stop = stop(doc.at("stop"));
  def.output.vtk_frames = doc.at("output").at("vtk_frames").get<std::uint64_t>();
  def.output.force_samples = doc.at("output").at("force_samples").get<std::uint64_t>();
  // No schema default (a default would change every resolved scenario's hash, so sweeps would
  // no longer find their finished runs): absent means ascii.
  def.output.vtk_format = doc.at("output").value("vtk_format", std::string("ascii"));
  const Json& limits = doc.at("limits");
  def.limits.max_steps = limits.at("max_steps").get<double>();
  def.limits.max_particles = limits.at("max_particles").get<double>();
  def.limits.max_memory = limits.at("max_memory").get<double>();
  def.limits.max_output = limits.at("max_output").get<double>();
  if (doc.contains("analysis"))
    def.analysis.fines_sieve = doc["analysis"].value("fines_sieve", def.analysis.fines_sieve);
  return def;
}

}  // namespace pelletdem
