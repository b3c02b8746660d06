// SPDX-License-Identifier: MIT
// build_run: a scenario's typed definition → the simulation and its protocol, in a few steps.
#include <algorithm>
#include <numeric>

#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"
#include "pelletdem/lammps_data.hpp"
#include "pelletdem/neighbor_list.hpp"
#include "pelletdem/packing_csv.hpp"
#include "pelletdem/packing_generator.hpp"
#include "pelletdem/pellet_copies.hpp"
#include "pelletdem/scenario.hpp"
#include "pelletdem/timestep.hpp"

namespace pelletdem {
namespace {

namespace fs = std::filesystem;

/// Runs a plugin's configure(), adding the scenario pointer to the plugin's own InputError.
template <class Fn>
void configure_with_pointer(const std::string& pointer, Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    throw InputError(pointer + e.pointer(), e.rule());
  }
}

Index material_index(const Simulation& sim, const std::string& name) {
  return *sim.materials.find(name);
}

void add_materials(const ScenarioDefinition& def, Simulation& sim) {
  for (const MaterialDefinition& m : def.materials)
    sim.materials.add(Material{m.name, m.youngs_modulus, m.poisson_ratio, m.density});
  for (const InteractionDefinition& it : def.interactions) {
    sim.materials.set_interaction(
        material_index(sim, it.first), material_index(sim, it.second),
        InteractionProperties{it.friction, it.rolling_friction, it.restitution});
  }
}

/// The particles as given, before they are stored: their initial state, the storage order
/// (spatial for files and generators) and a packing file's id column (empty: none).
struct ParticleInputs {
  std::vector<ParticleInit> inits;
  std::vector<std::size_t> order;
  std::vector<std::uint64_t> file_ids;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> bond_ids;  ///< a LAMMPS file's Bonds
};

ParticleInputs inline_inputs(const std::vector<InlineParticle>& list, Index default_material,
                             Simulation& sim) {
  ParticleInputs in;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const InlineParticle& p = list[k];
    if (p.applied_force) {
      sim.applied_force.resize(list.size(), Vec3::Zero());
      sim.applied_force[k] = *p.applied_force;
    }
    if (p.applied_torque) {
      sim.applied_torque.resize(list.size(), Vec3::Zero());
      sim.applied_torque[k] = *p.applied_torque;
    }
    in.inits.push_back(ParticleInit{
        p.position, p.radius, p.velocity, p.angular_velocity,
        p.material ? material_index(sim, *p.material) : default_material, p.kinematic});
  }
  return in;
}

std::vector<Sphere> packed_spheres(const ParticlesDefinition& def, const fs::path& base_dir,
                                   const PluginRegistry& registry, ParticleInputs& in) {
  if (const PackingFileSource* file = def.file()) {
    if (file->format == "lammps_data") {
      LammpsData data =
          read_lammps_data(base_dir / file->path, "/particles/file/path", file->length_unit_m);
      in.file_ids = std::move(data.ids);
      in.bond_ids = std::move(data.bonds);
      return std::move(data.spheres);
    }
    return read_packing_csv(base_dir / file->path, "/particles/file/path", file->overlap_tolerance,
                            &in.file_ids);
  }
  const ModelReference& generator = *def.generator();
  auto gen = registry.create<PackingGenerator>(generator.model);
  configure_with_pointer("/particles/generator/params", [&] { gen->configure(generator.params); });
  std::vector<Sphere> spheres = gen->generate(def.packing_seed);
  if (spheres.empty())
    throw InputError("/particles/generator", "the generator produced no spheres");
  return spheres;
}

ParticleInputs packed_inputs(const ParticlesDefinition& def, const fs::path& base_dir,
                             const PluginRegistry& registry, Index default_material) {
  ParticleInputs in;
  std::vector<Sphere> spheres = packed_spheres(def, base_dir, registry, in);
  std::vector<Sphere> pellet;  // the copied pellet, for a bed's pellet-by-pellet order
  if (def.copies > 0) {
    if (!in.bond_ids.empty())
      throw InputError("/particles/copies",
                       "a file's bond list is not copied: give no copies "
                       "with a LAMMPS file that has Bonds");
    pellet = spheres;
    spheres = copy_pellets(spheres, in.file_ids,
                           {def.copies, def.copies_min, def.copies_max, def.packing_seed});
  }
  for (const auto& s : spheres)
    in.inits.push_back(
        ParticleInit{s.position, s.radius, Vec3::Zero(), Vec3::Zero(), default_material, false});
  if (def.spatial_order)
    in.order = def.copies > 0 ? bed_order(pellet, spheres) : packing_order(spheres);
  return in;
}

void add_particles(const ScenarioDefinition& def, const fs::path& base_dir,
                   const PluginRegistry& registry, Simulation& sim) {
  const Index default_material = material_index(sim, def.particles.material);
  if (def.bond && def.bond->bonds_from_file) {
    const PackingFileSource* file = def.particles.file();
    if (file == nullptr || file->format != "lammps_data")
      throw InputError("/bond/bonds_from_file",
                       "needs /particles/file with format lammps_data (its Bonds section)");
  }
  ParticleInputs in = def.particles.inline_particles()
                          ? inline_inputs(*def.particles.inline_particles(), default_material, sim)
                          : packed_inputs(def.particles, base_dir, registry, default_material);
  if (in.order.empty()) {
    in.order.resize(in.inits.size());
    std::iota(in.order.begin(), in.order.end(), std::size_t{0});
  }
  if (def.particles.target_mass) {
    // Density from the packing's actual solid volume, so the pellet has the target mass
    // (docs/theory.md §5.6).
    double volume = 0.0;
    for (const auto& init : in.inits)
      volume += 4.0 / 3.0 * kPi * init.radius * init.radius * init.radius;
    // A bed of copies: the target mass is each copy's (the pellet's), docs/theory.md §5.7.
    if (def.particles.copies > 0) volume /= static_cast<double>(def.particles.copies);
    sim.materials.set_density(default_material, *def.particles.target_mass / volume);
  }
  sim.particles.reserve(in.inits.size());
  for (const std::size_t k : in.order) {
    sim.particles.add(in.inits[k], sim.materials[in.inits[k].material].density);
    // The stable id: the packing file's id column if it has one, else the input order.
    sim.particles.id.back() = in.file_ids.empty() ? k : in.file_ids[k];
  }
  if (def.bond && def.bond->bonds_from_file) {
    if (in.bond_ids.empty())
      throw InputError("/bond/bonds_from_file",
                       "the particles file lists no bonds (no Bonds "
                       "section, or an empty one)");
    sim.bond_creation.pairs_by_id = std::move(in.bond_ids);
    sim.bond_creation.from_pairs = true;
  }
}

void add_models(const ScenarioDefinition& def, const PluginRegistry& registry, Simulation& sim) {
  sim.contact_info = *registry.find(PluginKind::contact, def.contact.model);
  sim.contact_model = registry.create<ContactModel>(sim.contact_info.name);
  configure_with_pointer("/contact/params",
                         [&] { sim.contact_model->configure(def.contact.params); });
  for (std::size_t k = 0; k < def.geometry.size(); ++k) {
    const GeometryDefinition& g = def.geometry[k];
    GeometryEntry entry;
    entry.name = g.name;
    entry.info = *registry.find(PluginKind::geometry, g.model.model);
    entry.material = material_index(sim, g.material);
    entry.object = registry.create<Geometry>(entry.info.name);
    configure_with_pointer("/geometry/" + std::to_string(k) + "/params",
                           [&] { entry.object->configure(g.model.params); });
    sim.geometry.push_back(std::move(entry));
  }
  sim.seed = def.seed;
  sim.local_damping = def.local_damping;
  if (def.bond) {
    const BondDefinition& b = *def.bond;
    sim.bond_info = *registry.find(PluginKind::bond, b.model.model);
    sim.bond_model = registry.create<BondModel>(sim.bond_info.name);
    configure_with_pointer("/bond/params", [&] { sim.bond_model->configure(b.model.params); });
    sim.bond_creation.contact_radius_multiplier = b.contact_radius_multiplier.value_or(1.0);
    sim.bond_creation.target_coordination_number = b.target_coordination_number.value_or(0.0);
    sim.bond_creation.time = b.creation_time;
    sim.bond_creation.contact_while_bonded = b.contact_while_bonded;
  }
}

/// The initial step (docs/theory.md §1.3): a fraction of the Rayleigh step, or the fixed value,
/// refused above the Rayleigh limit.
void set_time_step(const TimeStepDefinition& ts, Simulation& sim) {
  const double dt_rayleigh = rayleigh_timestep(sim.particles, sim.materials);
  sim.fixed_dt = ts.fixed;
  sim.bond_fraction = ts.bond_fraction;
  sim.contact_fraction = ts.contact_fraction;
  if (!ts.fixed) {
    sim.dt = ts.rayleigh_fraction * dt_rayleigh;
    return;
  }
  sim.dt = *ts.value;
  if (sim.dt > dt_rayleigh) {
    throw InputError("/time_step/value",
                     "time step " + format_number(sim.dt) + " s exceeds the stable limit " +
                         format_number(dt_rayleigh) + " s (Rayleigh time step, paper Eq. 20)");
  }
}

/// Bonds formed at t = 0 enter the time step now (auto: reduced; fixed: refused if too large).
void create_initial_bonds(Simulation& sim) {
  if (!sim.bond_model || sim.bond_creation.time > 0.0) return;
  try {
    sim.create_bonds();
  } catch (const RunError& e) {
    const bool cn = sim.bond_creation.target_coordination_number > 0.0 && sim.bonds.size() == 0;
    throw InputError(cn ? "/bond/target_coordination_number" : "/time_step/value", e.cause());
  }
}

/// The domain: given, or the initial extent of particles and geometry anchors enlarged by its
/// size on every side.
void set_domain(const DomainDefinition& domain, Simulation& sim) {
  sim.remove_escaped = domain.remove_on_exit;
  if (domain.min) {
    sim.domain_min = *domain.min;
    sim.domain_max = *domain.max;
    return;
  }
  Vec3 lo = sim.particles.position[0], hi = lo;
  double r_max = 0.0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    lo = lo.cwiseMin(sim.particles.position[i]);
    hi = hi.cwiseMax(sim.particles.position[i]);
    r_max = std::max(r_max, sim.particles.radius[i]);
  }
  for (const auto& g : sim.geometry) {
    lo = lo.cwiseMin(g.anchor());
    hi = hi.cwiseMax(g.anchor());
  }
  const double size = std::max((hi - lo).maxCoeff(), 10.0 * r_max);
  sim.domain_min = lo - Vec3::Constant(size);
  sim.domain_max = hi + Vec3::Constant(size);
}

/// Input problems that only show with the particles in place are input errors, not run errors.
void check_particles_in_domain(const Simulation& sim) {
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    const Vec3& x = sim.particles.position[i];
    if ((x.array() < sim.domain_min.array()).any() || (x.array() > sim.domain_max.array()).any()) {
      throw InputError("/domain", "particle " + std::to_string(i) + " at (" + format_number(x.x()) +
                                      ", " + format_number(x.y()) + ", " + format_number(x.z()) +
                                      ") m lies outside the domain");
    }
  }
}

void check_distinct_centres(const Simulation& sim) {
  NeighborList close;
  close.rebuild(sim.particles, {});
  for (std::size_t k = 0; k < close.size(); ++k) {
    const Index i = close.first[k], j = close.second[k];
    const double d = (sim.particles.position[j] - sim.particles.position[i]).norm();
    if (d <= 1e-9 * (sim.particles.radius[i] + sim.particles.radius[j])) {
      throw InputError("/particles", "particles " + std::to_string(i) + " and " +
                                         std::to_string(j) + " have coincident centres");
    }
  }
}

void initialize(Simulation& sim) {
  try {
    sim.initialize();
  } catch (const RunError& e) {
    // The initial loads are in place when the checks run: a fixed step above the contacts' bound
    // is the time step's fault, anything else the particles'.
    const bool step = sim.fixed_dt && sim.dt > std::min(sim.contact_timestep_limit(),
                                                        sim.combined_timestep_limit());
    throw InputError(step ? "/time_step/value" : "/particles",
                     "initial state is invalid: " + e.cause());
  }
}

double smallest_radius(const ParticleStore& p) {
  return *std::min_element(p.radius.begin(), p.radius.end());
}

}  // namespace

Run build_run(const Scenario& scenario, const PluginRegistry& registry) {
  const ScenarioDefinition& def = scenario.definition;
  auto sim = std::make_unique<Simulation>();
  add_materials(def, *sim);
  add_particles(def, scenario.base_dir, registry, *sim);
  add_models(def, registry, *sim);
  sim->gravity = def.gravity;
  // May add plates; an impact turns and launches the pellet (before its bonds form).
  auto protocol = make_protocol(def.protocol, def.analysis.fines_sieve, *sim);
  sim->neighbors.set_skin(def.neighbor_skin_fraction * smallest_radius(sim->particles));
  set_time_step(def.time_step, *sim);
  // The bond VTK frames show each bond's loads, from the initial state's on; nothing else needs
  // them kept.
  sim->keep_bond_loads(def.output.vtk_frames > 0);
  create_initial_bonds(*sim);
  set_domain(def.domain, *sim);
  check_particles_in_domain(*sim);
  check_distinct_centres(*sim);
  initialize(*sim);
  return Run{std::move(sim), std::move(protocol)};
}

std::unique_ptr<Simulation> build_simulation(const Scenario& scenario,
                                             const PluginRegistry& registry) {
  return std::move(build_run(scenario, registry).simulation);
}

}  // namespace pelletdem
