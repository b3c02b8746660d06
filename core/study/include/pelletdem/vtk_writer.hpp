// SPDX-License-Identifier: MIT
#pragma once
/// VTK XML PolyData (.vtp) frames and a .pvd series file per kind that ParaView opens as one
/// time series each (README "VTK output"; scripts/paraview_open_run.py): particles (Glyph
/// filter with "radius" scale), the unbroken bonds as lines, the broken bonds as points where
/// they broke, and the kernel plates as squares.
#include <filesystem>
#include <vector>

#include "pelletdem/bond_model.hpp"
#include "pelletdem/output_directory.hpp"
#include "pelletdem/particle_store.hpp"
#include "pelletdem/simulation.hpp"
#include "pelletdem/state_archive.hpp"
#include "pelletdem/vtp_file.hpp"

namespace pelletdem {

class Simulation;

/// Writes one frame: points at the centres; point data id, radius, mass, the fragment index
/// (docs/theory.md §7.7: 0 the largest; when `fragment_of` is given), debris (1: in a fragment
/// passing the fines sieve; when given), velocity, angular_velocity, force, torque, and, when the
/// store tracks it, orientation (unit quaternion w, x, y, z from the start of the run). Full
/// precision (%.17g): a frame is the state an analysis reads.
void write_particles_vtp(const std::filesystem::path& file, const ParticleStore& particles,
                         const std::vector<std::size_t>* fragment_of = nullptr,
                         const std::vector<std::uint8_t>* debris = nullptr,
                         VtkEncoding encoding = VtkEncoding::ascii);

/// Writes the unbroken bond network: one line per bond that is intact or was removed whole
/// with debris (`debris`, per bond, may be empty) between the current centres; broken bonds
/// leave the line set (write_broken_bonds_vtp). Cell data: state (1 intact, 2 removed with
/// debris), the two particles' stable ids, the end loads on the first particle in the bond's
/// axis (first → second centre) — axial_force_N (tension positive), shear_force_N (magnitude),
/// twisting_moment_Nm (signed about the axis), bending_moment_first_Nm / _second_Nm (magnitudes
/// at each end) — and each declared failure mode's measure/limit ratio (`ratio_<mode>`: signed
/// for the normal modes, negative where the extreme fibre is compressed; a bond breaks when one
/// reaches 1).
/// The ratios come from `model` (BondModel::stress_ratios).
void write_bonds_vtp(const std::filesystem::path& file, const ParticleStore& particles,
                     const BondStore& bonds, const BondModel& model,
                     const std::vector<FailureMode>& modes,
                     const std::vector<std::uint8_t>& debris = {},
                     VtkEncoding encoding = VtkEncoding::ascii);

/// The broken bonds so far, one point each at the bond's midpoint when it broke: break_time_s,
/// break_step, the two particles' stable ids, modes (bit m set: failure mode m was met), and
/// each mode's measure and limit at the break (as breaks.csv).
void write_broken_bonds_vtp(const std::filesystem::path& file,
                            const std::vector<BreakRecord>& breaks,
                            const std::vector<FailureMode>& modes,
                            VtkEncoding encoding = VtkEncoding::ascii);

/// The kernel plates (compression, impact) as squares in their planes, centred on the
/// particles' centroid projected onto each, 1.25 × the particles' largest extent on a side;
/// cell data geometry_index, reaction_force_N, max_overlap_m, contacts. Plugin geometries are
/// not drawn (they carry no shape the kernel knows).
void write_plates_vtp(const std::filesystem::path& file, const Simulation& sim,
                      VtkEncoding encoding = VtkEncoding::ascii);

class VtkSeries {
 public:
  /// `modes`: the bond model's failure modes (Simulation::failure_modes()), for the bond frames.
  /// `fines_sieve` (m): the sieve of the particles' debris flag; `encoding`: /output/vtk_format.
  explicit VtkSeries(OutputDirectory& directory, std::vector<FailureMode> modes = {},
                     double fines_sieve = 0.0, VtkEncoding encoding = VtkEncoding::ascii)
      : dir_(directory), modes_(std::move(modes)), fines_sieve_(fines_sieve), encoding_(encoding) {}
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
  /// run.pvd: every series' frames as parts 0 (particles), 1 (bonds), 2 (broken bonds) and
  /// 3 (plates) of one collection.
  void write_run_pvd();
  OutputDirectory& dir_;
  std::vector<FailureMode> modes_;
  std::vector<std::pair<double, std::string>> entries_;
  double fines_sieve_;
  VtkEncoding encoding_;
  std::vector<std::pair<double, std::string>> bond_entries_;
  std::vector<std::pair<double, std::string>> broken_entries_, plate_entries_;
  std::uint64_t written_ = 0;  ///< frames written so far (file names stay unique after thinning)
};

}  // namespace pelletdem
