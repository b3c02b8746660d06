// SPDX-License-Identifier: MIT
#pragma once
/// VTK XML PolyData (.vtp) frames of the particles and a .pvd series file
/// that ParaView opens as one time series (Glyph filter with "radius" scale).
#include <filesystem>
#include <vector>

#include "pelletdem/bond_model.hpp"
#include "pelletdem/output_directory.hpp"
#include "pelletdem/particle_store.hpp"
#include "pelletdem/state_archive.hpp"

namespace pelletdem {

class Simulation;

/// Writes one frame: points at the centres; point data id, radius, mass, the fragment index
/// (docs/theory.md §7.7: 0 the largest; when `fragment_of` is given), velocity,
/// angular_velocity, force. Full precision (%.17g): a frame is the state an analysis reads.
void write_particles_vtp(const std::filesystem::path& file, const ParticleStore& particles,
                         const std::vector<std::size_t>* fragment_of = nullptr);

/// Writes the bond network: one line per bond between the current centres; cell data
/// state (1 intact, 0 broken, 2 removed whole with debris: `debris`, per bond, may be empty)
/// and the measure/limit ratio of each declared failure mode (`ratio_<mode>`).
void write_bonds_vtp(const std::filesystem::path& file, const ParticleStore& particles,
                     const BondStore& bonds, const std::vector<FailureMode>& modes,
                     const std::vector<std::uint8_t>& debris = {});

class VtkSeries {
 public:
  /// `modes`: the bond model's failure modes (Simulation::failure_modes()), for the bond frames.
  explicit VtkSeries(OutputDirectory& directory, std::vector<FailureMode> modes = {})
      : dir_(directory), modes_(std::move(modes)) {}
  /// Writes particles_<frame>.vtp with each sphere's fragment (and bonds_<frame>.vtp once bonds
  /// exist) of the simulation now, and rewrites the .pvd series files listing every frame so far.
  void write_frame(const Simulation& sim);
  std::size_t frames() const { return entries_.size(); }
  /// The time of the last frame (frames() > 0).
  double last_time() const { return entries_.back().first; }
  /// Removes the odd frames (1, 3, 5, …) from disk and from the series (ThinningCadence).
  void drop_odd_frames();
  /// Checkpoints: the frames so far; restore_state() also rewrites the .pvd files to list
  /// exactly them (a frame written after the checkpoint is written again when it comes).
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);

 private:
  OutputDirectory& dir_;
  std::vector<FailureMode> modes_;
  std::vector<std::pair<double, std::string>> entries_;
  std::vector<std::pair<double, std::string>> bond_entries_;
  std::uint64_t written_ = 0;  ///< frames written so far (file names stay unique after thinning)
};

}  // namespace pelletdem
