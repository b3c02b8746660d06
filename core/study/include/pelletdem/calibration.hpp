// SPDX-License-Identifier: MIT
#pragma once
/// Calibration of scenario parameters to experimental KPIs (docs/calibration.md).
///
/// Objective at a parameter point x, over the chosen tests t and KPIs k:
///   z_tk = (mean_r y_tk(x, r) − μ_tk) / σ_tk,   J(x) = (1/K) Σ_tk z_tk²,
/// the realisation mean over strength seeds r, the experiment's mean μ and
/// standard deviation σ; every KPI is inside ±1σ when max |z| ≤ 1.
/// Screening: a space-filling design, and each KPI's standardised regression
/// coefficients SRC_j = b_j·sd(u_j)/sd(y) on the unit coordinates u (Saltelli
/// et al. 2008, §1.2.5). Then an NLopt local derivative-free optimiser
/// (BOBYQA: Powell 2009) from the best screening point, in unit coordinates.
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pelletdem/experiment_targets.hpp"
#include "pelletdem/kpi_statistics.hpp"
#include "pelletdem/sweep.hpp"

namespace pelletdem {

struct CalibrationSpec {
  std::string name;
  std::filesystem::path file;
  std::map<std::string, BaseScenario> tests;                     ///< test → base scenario
  std::map<std::string, std::map<std::string, Target>> targets;  ///< test → KPI → target
  std::vector<std::string> kpis;
  std::vector<SweepParameter> parameters;
  std::vector<double> start;  ///< unit coordinates (0.5 where not given)
  std::vector<std::uint64_t> seeds;
  std::string screening_design;
  std::size_t screening_points = 0;
  std::uint64_t screening_seed = 1;
  std::string algorithm;
  std::size_t max_evaluations = 0;
  double initial_step = 0.15, xtol = 0.01, stop_objective = 0.0;
  double stop_max_abs_z = 0.0;  ///< stop once every KPI mean is within this many sigma (0: off)
  nlohmann::json document;
};

/// Reads and validates a calibration file; every base scenario and parameter is checked
/// (one probe run per test is built and validated at the start point).
CalibrationSpec load_calibration_file(const std::filesystem::path& file, PluginRegistry& registry);

/// One evaluated point.
struct Evaluation {
  std::size_t index = 0;
  std::string phase;                                                    ///< screening, optimizer
  std::vector<double> values;                                           ///< parameter values
  std::map<std::string, std::map<std::string, SampleStatistics>> kpis;  ///< test → KPI
  std::map<std::string, std::map<std::string, double>> z;
  double objective = 0.0;
  double max_abs_z = 0.0;
  std::size_t runs = 0, unfinished = 0;
  double run_wall_time_s = 0.0;  ///< the runs' own wall times, summed (reused runs included)
  std::vector<std::string> run_hashes;
};

struct CalibrationContext {
  std::filesystem::path out_dir;
  /// Runs a batch (all tests × seeds of a point, or a whole screening design) and returns the
  /// outcomes in order: the sweep engine, local or over MPI.
  std::function<std::vector<RunOutcome>(const std::vector<SweepRun>&)> execute;
  bool write_outputs = true;  ///< false on MPI ranks other than 0
  bool quiet = false;
};

struct CalibrationResult {
  std::vector<Evaluation> history;
  std::size_t best = 0;
  nlohmann::json calibration;  ///< what calibration.json holds
};

/// Screening, optimisation, and the outputs: calibration.json, history.csv, sensitivity.csv and
/// .md, calibrated_<test>.png (all realisations over the experimental band).
CalibrationResult run_calibration(const CalibrationSpec& spec, PluginRegistry& registry,
                                  const CalibrationContext& context);

}  // namespace pelletdem
