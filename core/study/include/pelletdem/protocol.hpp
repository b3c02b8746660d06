// SPDX-License-Identifier: MIT
#pragma once
/// Loading protocols: what drives a run and decides when it is over. `free`
/// only runs to the stop criteria; `uniaxial` and `diametrical` (docs/theory.md §7) place
/// two plates, close them, sample the plate forces into a stress–strain curve
/// and stop when the specimen has failed; `impact` (§7.8) launches the pellet at a fixed plate
/// and stops when the fragments rebound or come to rest.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "pelletdem/output_directory.hpp"
#include "pelletdem/run_status.hpp"
#include "pelletdem/scenario_definition.hpp"
#include "pelletdem/state_archive.hpp"

namespace pelletdem {

class Simulation;

class Protocol {
 public:
  virtual ~Protocol() = default;
  /// Called after every step, with a read-only view of the kernel (plate reactions and
  /// positions, particles, bonds, energies): a protocol observes, it does not change the state.
  virtual void after_step(const Simulation& sim) = 0;
  /// Called before every step: the one place a protocol changes the state, explicitly (a
  /// repeated impact relaunches its fragment here). Default: nothing.
  virtual void before_step(Simulation& sim) { (void)sim; }
  virtual bool finished() const = 0;
  /// completed (free runs), failure or no_failure (compression).
  virtual RunStatus status() const = 0;
  virtual std::string stop_reason() const = 0;
  /// Expected number of steps (for progress and output cadence), or 0 if unknown.
  virtual double planned_steps(const Simulation& sim) const = 0;
  /// Fraction done by the protocol's own measure (0 if it has none).
  virtual double progress(const Simulation& sim) const = 0;
  /// What a progress line says of the run so far beyond step and time (a compression's strain
  /// and peak so far), and the bound its ETA runs to ("max_strain 0.3"; empty: the stop
  /// criteria, which the run reaches).
  virtual std::string progress_note(const Simulation& sim) const {
    (void)sim;
    return {};
  }
  virtual std::string progress_bound() const { return {}; }
  /// The protocol's results so far for progress.json (a compression's strain, stress and peak
  /// so far), SI units; empty where it has none.
  virtual nlohmann::json progress_json(const Simulation& sim) const {
    (void)sim;
    return nlohmann::json::object();
  }
  /// `--experiment FILE`: the experiment drawn on the protocol's figure (a compression);
  /// others refuse it, InputError("--experiment", …).
  virtual void set_experiment(const std::filesystem::path& file, const std::string& pellet);
  /// Opens the outputs the protocol writes as the run goes (called once, before the first step).
  virtual void open_outputs(OutputDirectory& out, const Simulation& sim) {
    (void)out;
    (void)sim;
  }
  /// Checkpoints: the protocol's own state (samples so far, its stop criterion's counters),
  /// restored on a protocol made from the same scenario. A protocol without state writes none.
  virtual void save_state(StateWriter& out) const { (void)out; }
  virtual void restore_state(StateReader& in) { (void)in; }
  /// Writes the protocol's outputs (curve, plot) and returns what goes into summary.json.
  virtual nlohmann::json finish(OutputDirectory& out, const Simulation& sim) = 0;
};

/// Makes the scenario's protocol; compression and impact protocols add their kernel-owned plates
/// to `sim` (Simulation::add_plate, before initialize()); an impact also turns, places and
/// launches the pellet. `fines_sieve` (m): the sieve of the impact's breakage check.
std::unique_ptr<Protocol> make_protocol(const ProtocolDefinition& protocol, double fines_sieve,
                                        Simulation& sim);

}  // namespace pelletdem
