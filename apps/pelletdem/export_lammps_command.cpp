// SPDX-License-Identifier: MIT
#include "export_lammps_command.hpp"

#include <filesystem>
#include <iostream>
#include <pelletdem/error.hpp>
#include <pelletdem/lammps_data.hpp>
#include <pelletdem/plugin_registry.hpp>
#include <pelletdem/scenario.hpp>

namespace pelletdem::cli {

int export_lammps_command(const std::string& scenario_file, const std::string& out,
                          bool overwrite) {
  namespace fs = std::filesystem;
  if (out.empty()) throw InputError("--out", "the data file to write is required");
  if (out.back() == '/' || fs::is_directory(out))
    throw InputError("--out", "'" + out + "' is a directory; give the data file's path");
  if (fs::exists(out) && !overwrite)
    throw InputError("--out", "'" + out + "' exists; add --overwrite to replace it");
  PluginRegistry registry;
  registry.load_default_locations();
  const Scenario scenario = load_scenario_file(scenario_file, registry);
  const auto sim = build_simulation(scenario, registry);
  if (sim->bond_model && !sim->bonds_created())
    throw InputError("/bond/creation_time",
                     "the bonds form after t = 0; export-lammps writes the bonds of t = 0");
  const ParticleStore& p = sim->particles;
  LammpsData data;
  std::vector<double> densities;
  for (std::size_t i = 0; i < p.size(); ++i) {
    data.spheres.push_back({p.position[i], p.radius[i]});
    // LAMMPS atom-IDs are positive: pelletdem's ids start at 0.
    data.ids.push_back(p.id[i] + 1);
    densities.push_back(sim->materials[p.material[i]].density);
  }
  for (std::size_t b = 0; b < sim->bonds.size(); ++b)
    data.bonds.emplace_back(p.id[sim->bonds.first[b]] + 1, p.id[sim->bonds.second[b]] + 1);
  write_lammps_data(out, data, densities, 0.0,
                    "LAMMPS data file (atom_style bpm/sphere, units si) of pelletdem scenario '" +
                        scenario.name() + "': atom-ID = pelletdem particle id + 1");
  std::cout << out << ": " << data.spheres.size() << " spheres, " << data.bonds.size()
            << " bonds (atom-ID = particle id + 1)\n";
  return 0;
}

}  // namespace pelletdem::cli
