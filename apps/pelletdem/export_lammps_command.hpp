// SPDX-License-Identifier: MIT
#pragma once
/// `pelletdem export-lammps SCENARIO --out FILE.data`: the scenario's spheres and the bonds it
/// forms at t = 0, as a LAMMPS data file for `atom_style bpm/sphere` (lammps_data.hpp), so the
/// same pellet runs in LAMMPS' BPM package (docs/performance.md, "The same pellet in both codes").
#include <string>

namespace pelletdem::cli {

/// Returns the exit code; refuses an existing --out unless `overwrite`.
int export_lammps_command(const std::string& scenario_file, const std::string& out, bool overwrite);

}  // namespace pelletdem::cli
