// SPDX-License-Identifier: MIT
#pragma once
/// LAMMPS data files (`read_data`) of spheres with bonds, so a pellet built or run in LAMMPS
/// (the BPM package) is run here on the same spheres and the same bond list (docs/performance.md,
/// "The same pellet in both codes"). Read: the header counts (`atoms`, `bonds`), the `Atoms`
/// section in the `bpm/sphere` layout (atom-ID molecule-ID atom-type diameter density x y z,
/// optionally three image flags) or the `sphere` layout (atom-ID atom-type diameter density
/// x y z [image flags]), chosen by the section's `# style` comment or, without one, by the
/// column count; and the `Bonds` section (bond-ID bond-type atom-1 atom-2). Other sections are
/// skipped. Lengths are multiplied by `length_unit_m` (1 for LAMMPS `units si`); the file's
/// densities and types are not used (the scenario's material is). Errors name the line.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pelletdem/packing_generator.hpp"

namespace pelletdem {

struct LammpsData {
  std::vector<Sphere> spheres;                                 ///< in the file's order, m
  std::vector<std::uint64_t> ids;                              ///< the atom-IDs, one per sphere
  std::vector<std::pair<std::uint64_t, std::uint64_t>> bonds;  ///< atom-ID pairs, file order
};

/// Throws InputError(pointer, "<file> line N: <what>") on a missing or malformed section, a
/// count that does not match the header, a repeated atom-ID, a bond naming an unknown atom,
/// itself, or a pair already bonded, and a non-positive diameter.
LammpsData read_lammps_data(const std::filesystem::path& file, const std::string& pointer,
                            double length_unit_m = 1.0);

/// Writes `data` as a LAMMPS data file for `atom_style bpm/sphere` in SI units (m, kg/m³), one
/// molecule, one atom and one bond type, the box the spheres' bounds plus `margin_m`, 17
/// significant digits (read_lammps_data reads it back exactly). `densities` has one entry per
/// sphere. Throws IoError.
void write_lammps_data(const std::filesystem::path& file, const LammpsData& data,
                       const std::vector<double>& densities, double margin_m,
                       const std::string& title);

}  // namespace pelletdem
