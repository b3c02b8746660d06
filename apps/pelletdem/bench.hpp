// SPDX-License-Identifier: MIT
#pragma once
/// `pelletdem bench`: fixed workloads built from the project's scenarios, timed per phase.
#include <cstdint>
#include <string>
#include <vector>

namespace pelletdem::cli {

struct BenchOptions {
  int threads = 1;
  int steps = 2000;
  int repeats = 3;
  std::string scenarios = "scenarios/paper";  ///< directory of the paper scenarios
  std::vector<std::string> workloads{"a", "b", "c"};
  std::string json;  ///< optional output file
  /// Workload d: a LAMMPS data file (bpm/sphere, with Bonds) run with its own bond list under
  /// workload a's materials, bond law and uniaxial protocol; lengths in units of length_unit_m.
  std::string packing;
  double length_unit_m = 1.0;
  std::uint64_t pellets = 64;  ///< workload e: copies of the 961-sphere pellet
};

int run_bench(const BenchOptions& options);

}  // namespace pelletdem::cli
