// SPDX-License-Identifier: MIT
#pragma once
/// VTK XML PolyData (.vtp) frames of the particles and a .pvd series file
/// that ParaView opens as one time series (Glyph filter with "radius" scale).
#include <filesystem>
#include <vector>

#include "pelletdem/bond_model.hpp"
#include "pelletdem/output_directory.hpp"
#include "pelletdem/particle_store.hpp"

namespace pelletdem {

/// Writes one frame: points at the centres; point data id, radius, velocity, angular_velocity,
/// force.
void write_particles_vtp(const std::filesystem::path& file, const ParticleStore& particles);

/// Writes the bond network: one line per bond between the current centres; cell data
/// state (1 intact, 0 broken) and the stress/strength ratios per mode.
void write_bonds_vtp(const std::filesystem::path& file, const ParticleStore& particles,
                     const BondStore& bonds);

class VtkSeries {
 public:
  explicit VtkSeries(OutputDirectory& directory) : dir_(directory) {}
  /// Writes particles_<frame>.vtp (and bonds_<frame>.vtp if bonds are given) and rewrites the
  /// .pvd series files listing every frame so far.
  void write_frame(double time, const ParticleStore& particles, const BondStore* bonds = nullptr);
  std::size_t frames() const { return entries_.size(); }

 private:
  OutputDirectory& dir_;
  std::vector<std::pair<double, std::string>> entries_;
  std::vector<std::pair<double, std::string>> bond_entries_;
};

}  // namespace pelletdem
