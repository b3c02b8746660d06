// SPDX-License-Identifier: MIT
#pragma once
/// Parameter sweeps: a base scenario, edits at JSON pointers, a design and
/// realisation seeds become a list of complete, validated scenarios (runs),
/// each named by the hash of its resolved document, so a finished run is found
/// again and reused. `pelletdem sweep` and `pelletdem calibrate` both run
/// through here (docs/calibration.md).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pelletdem/plugin_registry.hpp"

namespace pelletdem {

/// One varied input: the value is set at `pointer`, or multiplies the base numbers at each of
/// `multiply`.
struct SweepParameter {
  std::string name;
  std::string pointer;
  std::vector<std::string> multiply;
  std::optional<double> min, max;
  bool log_scale = false;
  bool integer = false;
  std::vector<double> values;
  /// For a parameter of discrete options (a model choice, a flag): the options; the parameter's
  /// value is the option's index, and the scenario gets the option itself.
  std::vector<nlohmann::json> choices;
  /// The value as the tables show it: the option for a choice, else the number.
  std::string display(double value, int digits = 10) const;
  /// The value at u in [0, 1] between the bounds (linear or logarithmic).
  double from_unit(double u) const;
  /// The inverse of from_unit.
  double to_unit(double value) const;
};

/// Sets `value` at `pointer` in a scenario document. The place must exist, or be a new key of
/// an existing object: a misspelt pointer is an InputError naming `where`, never a silently
/// added key.
void set_scenario_value(nlohmann::json& doc, const std::string& pointer,
                        const nlohmann::json& value, const std::string& where);

/// A base scenario, validated, with its defaults; edits apply to this document.
struct BaseScenario {
  std::filesystem::path file;
  std::filesystem::path base_dir;
  nlohmann::json document;
};

BaseScenario load_base_scenario(const std::filesystem::path& file, PluginRegistry& registry,
                                const std::string& pointer);

/// Sets each value of `overrides` (an object from JSON pointer to value) in the base scenario
/// and validates it again; errors name `at`.
void apply_overrides(BaseScenario& base, const nlohmann::json& overrides, PluginRegistry& registry,
                     const std::string& at);

/// One scenario of a sweep.
struct SweepRun {
  std::size_t point = 0;       ///< design point index
  std::vector<double> values;  ///< one per parameter
  std::uint64_t seed = 0;
  std::optional<std::uint64_t> packing_seed;
  std::string label;        ///< e.g. the test of a calibration ("" for a sweep)
  nlohmann::json document;  ///< complete and validated
  std::filesystem::path base_dir;
  std::string hash;  ///< 16 hex digits of the resolved document
};

/// Builds and validates one run: the values applied to the base, then the seeds. Throws
/// InputError naming `where` (e.g. "/design/values/3") and the scenario pointer at fault.
SweepRun make_sweep_run(const BaseScenario& base, const std::vector<SweepParameter>& parameters,
                        const std::vector<double>& values, std::uint64_t seed,
                        std::optional<std::uint64_t> packing_seed, PluginRegistry& registry,
                        const std::string& where);

/// Reads the parameters array of a sweep or calibration document (pointer `at`).
std::vector<SweepParameter> parse_sweep_parameters(const nlohmann::json& array,
                                                   const std::string& at);

struct SweepSpec {
  std::string name;
  BaseScenario base;
  std::vector<SweepParameter> parameters;
  std::vector<std::vector<double>> points;  ///< parameter values per design point
  std::vector<std::uint64_t> seeds;
  std::vector<std::uint64_t> packing_seeds;  ///< empty: the base packing for every run
  nlohmann::json document;
};

/// Reads and validates a sweep file (schemas/sweep.schema.json) and expands its design.
SweepSpec load_sweep_file(const std::filesystem::path& file, PluginRegistry& registry);

/// Every run of the sweep (points × packing seeds × seeds), each validated.
std::vector<SweepRun> expand_sweep(const SweepSpec& spec, PluginRegistry& registry);

/// What became of one run, read from its directory.
struct RunOutcome {
  std::string status;  ///< the summary's status, or "error" / "not_run"
  std::string stop_reason;
  std::string error;  ///< the error line of a run that ended without a usable summary
  nlohmann::json summary;
  bool finished() const;  ///< failure, no_failure or completed: reusable
};

struct SweepExecution {
  std::filesystem::path executable;  ///< the pelletdem binary each run is started with
  std::filesystem::path out_dir;     ///< runs go to out_dir/runs/<hash>/
  int jobs = 1;                      ///< runs at once (local)
  int threads = 1;                   ///< threads per run
  bool quiet = false;
  /// Hands out the next run index to execute, or nothing when all are taken (MPI: a counter
  /// shared by the ranks). Default: every run, in order, shared by the local jobs.
  std::function<std::optional<std::size_t>()> next;
};

std::filesystem::path run_directory(const std::filesystem::path& out_dir, const SweepRun& run);

/// Reads the outcome of a run from out_dir/runs/<hash>/.
RunOutcome read_outcome(const std::filesystem::path& out_dir, const SweepRun& run);

/// Claims a sweep or calibration directory: new, empty, or holding an earlier sweep of the same
/// kind (which is resumed). Anything else is refused naming --out.
void claim_sweep_directory(const std::filesystem::path& dir, const std::string& kind);

/// Copies into out_dir/runs/ each run that an earlier sweep or calibration directory finished
/// (found by its hash, so only an identical scenario is reused); returns how many.
std::size_t reuse_finished_runs(const std::vector<SweepRun>& runs,
                                const std::filesystem::path& out_dir,
                                const std::vector<std::filesystem::path>& earlier_dirs);

/// Runs every run that has no finished outcome (each as `pelletdem run` in its own process,
/// `jobs` at once) and returns all outcomes in run order.
std::vector<RunOutcome> execute_sweep(const std::vector<SweepRun>& runs,
                                      const SweepExecution& execution);

/// sweep.csv and sweep.md in `dir`: one row per run (values, seeds, status, KPIs with units,
/// wall time) and, in the Markdown, mean ± sd per point over its realisations.
void write_sweep_tables(const std::filesystem::path& dir, const std::string& title,
                        const std::vector<SweepParameter>& parameters,
                        const std::vector<SweepRun>& runs, const std::vector<RunOutcome>& outcomes);

}  // namespace pelletdem
