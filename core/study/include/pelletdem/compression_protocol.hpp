// SPDX-License-Identifier: MIT
#pragma once
#include <fstream>
#include <memory>
/// Uniaxial and diametrical compression between two kinematic plates (docs/theory.md §7,
/// paper Eqs. 1–4):
///   uniaxial     σ = F/(π r²),  ε = (l0 − l)/l0
///   diametrical  σ = F/(r l0),  ε = (d0 − d)/d0     (Eq. 3 as printed; the standard
///                Brazilian 2F/(π d l) = F/(π r l) is written too, docs/theory.md §10 (A18))
/// with F = ½(F_top + F_bottom) averaged over each sampling interval of plate closing,
/// and l = plate gap + deepest overlap at each plate (docs/theory.md §10 (A17)). The run stops when
/// F ≤ (1 − drop)·F_peak for `drop_samples` consecutive samples ("failure"), or at the
/// maximum strain ("no_failure").
#include <vector>

#include "pelletdem/compression_analysis.hpp"
#include "pelletdem/compression_settings.hpp"
#include "pelletdem/experiment_overlay.hpp"
#include "pelletdem/protocol.hpp"
#include "pelletdem/types.hpp"

namespace pelletdem {

struct CompressionSample {
  double time, gap, force_top, force_bottom, force, length, strain, stress, brazilian_stress;
  std::size_t broken;
  std::vector<std::size_t> broken_by_mode;  ///< per declared failure mode
  double kinetic_energy, bond_energy;
};

class CompressionProtocol final : public Protocol {
 public:
  /// Adds the two plates to `sim` (before initialize()).
  CompressionProtocol(CompressionSettings settings, Simulation& sim);
  void after_step(const Simulation& sim) override;
  bool finished() const override { return finished_; }
  RunStatus status() const override { return status_; }
  std::string stop_reason() const override { return stop_reason_; }
  double planned_steps(const Simulation& sim) const override;
  double progress(const Simulation& sim) const override;
  std::string progress_note(const Simulation& sim) const override;
  std::string progress_bound() const override;
  nlohmann::json progress_json(const Simulation& sim) const override;
  void set_experiment(const std::filesystem::path& file, const std::string& pellet) override;
  /// curve.csv, one row per sample, each written whole and flushed as it is taken (the samples
  /// so far first: a resumed run rewrites the curve up to its checkpoint).
  void open_outputs(OutputDirectory& out, const Simulation& sim) override;
  void save_state(StateWriter& out) const override;
  void restore_state(StateReader& in) override;
  nlohmann::json finish(OutputDirectory& out, const Simulation& sim) override;

  const std::vector<CompressionSample>& samples() const { return samples_; }
  double initial_length() const { return l0_; }
  double stress_of(double force) const;

 private:
  /// The sample of the largest force so far (0 with none): the progress line and progress.json.
  std::size_t peak_sample() const;
  void take_sample(const Simulation& sim);

  CompressionSettings s_;
  Vec3 axis_ = Vec3::UnitZ();
  std::size_t bottom_ = 0, top_ = 0;  // geometry indices
  double l0_ = 0.0;
  double closing_rate_ = 0.0;
  double next_sample_ = 0.0;
  double sum_top_ = 0.0, sum_bottom_ = 0.0;
  std::size_t accumulated_ = 0;
  double peak_force_ = 0.0;
  int below_ = 0;
  bool finished_ = false;
  RunStatus status_ = RunStatus::no_failure;
  std::string stop_reason_;
  std::vector<CompressionSample> samples_;
  std::vector<std::string> mode_names_;  // the bond model's failure modes (curve columns)
  std::unique_ptr<std::ofstream> curve_;
  std::string curve_file_;
  std::optional<ExperimentOverlay> experiment_;
  std::filesystem::path experiment_file_;
};

}  // namespace pelletdem
