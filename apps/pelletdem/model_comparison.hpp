// SPDX-License-Identifier: MIT
#pragma once
/// The model-comparison suite: the same verification cases (axial pull, cantilever,
/// torsion, break in each mode, objectivity) and small compressions run with every bond
/// model a suite names, each result beside its analytic or reference value.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pelletdem/output_directory.hpp"
#include "pelletdem/plugin_registry.hpp"

namespace pelletdem {

struct ComparisonRow {
  std::string case_name;
  std::string model;
  std::string quantity;  ///< what was measured, with its unit
  double measured = 0.0;
  double reference = 0.0;  ///< analytic value (NaN where there is none)
  double error = 0.0;      ///< relative error (absolute where the reference is 0)
  double tolerance = 0.0;
  std::string verdict;  ///< "pass", "fail", or "info" (no reference)
};

/// Runs the suite (schemas/comparison_suite.schema.json): {"models": [{"model", "params"}],
/// "cases": [names], "compression": {...} optional}. Throws InputError for a bad suite.
std::vector<ComparisonRow> run_comparison(const nlohmann::json& suite,
                                          const PluginRegistry& registry);

/// Writes comparison.md and comparison.csv into `dir`.
/// Writes comparison.csv and comparison.md into a claimed output directory (each file listed in
/// its manifest first, so a rerun with --overwrite removes exactly these).
void write_comparison(const std::vector<ComparisonRow>& rows, OutputDirectory& out);

/// Every case name the suite knows.
const std::vector<std::string>& comparison_cases();

}  // namespace pelletdem
