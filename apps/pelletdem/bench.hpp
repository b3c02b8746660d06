// SPDX-License-Identifier: MIT
#pragma once
/// `pelletdem bench`: fixed workloads built from the project's scenarios, timed per phase.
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
};

int run_bench(const BenchOptions& options);

}  // namespace pelletdem::cli
