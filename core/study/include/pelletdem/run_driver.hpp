// SPDX-License-Identifier: MIT
#pragma once
/// Runs a built simulation to its stop criterion and writes the outputs:
/// scenario.json (the resolved scenario), forces.csv (geometry force time
/// series), a VTK particle series, and summary.json — written last, through a temporary file and a
/// rename, so an interrupted run never leaves a summary that looks complete.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "pelletdem/scenario.hpp"

namespace pelletdem {

struct RunOptions {
  std::filesystem::path out_dir;
  bool quiet = false;
  bool overwrite = false;  ///< replace an earlier run's outputs in out_dir (see OutputDirectory)
  int threads = 1;         ///< at most this many OpenMP threads
  /// Let a ThreadGovernor step with one thread while that is faster (a busy machine); false:
  /// always `threads`.
  bool adaptive_threads = true;
  double progress_interval_s = 2.0;  ///< wall seconds between progress lines
  /// Called at each progress report with what progress.json gets (the Python module's callback;
  /// it may ask the run to stop with set_interrupt_signal()).
  std::function<void(const nlohmann::json&)> on_progress;
  bool progress_bar = false;  ///< redraw one progress line in place (stdout is a terminal)
  /// Checkpoints (checkpoint.bin, docs/theory.md §1.4) every this many steps and/or wall
  /// seconds (0: none); an interrupted run (SIGINT, SIGTERM) always writes one.
  std::uint64_t checkpoint_every_steps = 0;
  double checkpoint_every_seconds = 0.0;
  /// Continue the run in out_dir from its checkpoint (the scenario is out_dir/scenario.json).
  bool resume = false;
  /// Tests: behave as if SIGTERM arrived during this step (0: never).
  std::uint64_t interrupt_at_step = 0;
};

/// Returns the summary (also written to out_dir/summary.json). On instability the summary
/// says so (status "unstable", step, cause) and the RunError is rethrown. With `resume`, the
/// run continues from out_dir/checkpoint.bin (refused, InputError("--resume", …), when it is
/// missing, of another format or scenario, truncated or corrupted) and ends with the outputs
/// and state of the uninterrupted run (summary `state_hash`).
nlohmann::json run_simulation(const Scenario& scenario, Run& run, const RunOptions& options);

/// The number of steps the run plans (its stop criteria, or the compression protocol's
/// max_strain). Throws InputError("/stop", …) when nothing would stop the run.
double planned_run_steps(const Scenario& scenario, const Run& run);

/// True when the run's length is its protocol's bound (max_strain, max_time) rather than its
/// stop criteria: it usually ends earlier, and its outputs follow a ThinningCadence.
bool run_ends_on_protocol(const Scenario& scenario, const Run& run);

/// What a run plans to do, estimated before it starts.
struct RunPlan {
  double steps = 0.0;
  std::uint64_t vtk_frames = 0;  ///< particle frames (plus one bond frame each with bonds)
  double memory_bytes = 0.0;     ///< estimate: particles, bonds, contacts and their histories
  double output_bytes = 0.0;     ///< estimate: VTK frames, force rows, break records
};

/// The plan of `run`, checked against the scenario's `/limits` (and the steps an unsigned
/// 64-bit counter can hold): throws InputError("/limits/<key>", …) naming the estimate and the
/// limit when one is exceeded. `run` and `validate` both call it.
RunPlan check_run_plan(const Scenario& scenario, const Run& run);

/// Writes JSON through `<file>.tmp` and an atomic rename.
void write_json_atomically(const std::filesystem::path& file, const nlohmann::json& value);

}  // namespace pelletdem
