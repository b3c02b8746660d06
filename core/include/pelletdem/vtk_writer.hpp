// SPDX-License-Identifier: MIT
#pragma once
/// VTK XML PolyData (.vtp) frames of the particles and a .pvd series file
/// that ParaView opens as one time series (Glyph filter with "radius" scale).
#include <filesystem>
#include <vector>

#include "pelletdem/particle_store.hpp"

namespace pelletdem {

/// Writes one frame: points at the centres; point data id, radius, velocity, angular_velocity, force.
void write_particles_vtp(const std::filesystem::path& file, const ParticleStore& particles);

class VtkSeries {
 public:
  explicit VtkSeries(std::filesystem::path directory) : dir_(std::move(directory)) {}
  /// Writes particles_<frame>.vtp and rewrites particles.pvd listing every frame so far.
  void write_frame(double time, const ParticleStore& particles);
  std::size_t frames() const { return entries_.size(); }

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace pelletdem
