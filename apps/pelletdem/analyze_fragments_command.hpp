// SPDX-License-Identifier: MIT
#pragma once
/// `pelletdem analyze-fragments RUN_DIR`: the fragment and fines analysis (docs/theory.md §7.7)
/// recomputed from a finished run's VTK frames, at its end or at a chosen time or strain.
#include <optional>
#include <string>

namespace pelletdem::cli {

struct AnalyzeFragmentsOptions {
  std::string run_dir;
  std::optional<double> time;    ///< s: the frame nearest to it (default: the last frame)
  std::optional<double> strain;  ///< the frame nearest the first curve.csv sample at this strain
  std::optional<double> sieve;   ///< m (default: the run's /analysis/fines_sieve, else 3.15 mm)
  std::string csv;               ///< write the fragment table here (and a .png beside it)
  bool overwrite = false;
};

/// Prints the fragment summary (JSON) of the chosen frame; returns the exit code.
int analyze_fragments_command(const AnalyzeFragmentsOptions& options);

}  // namespace pelletdem::cli
