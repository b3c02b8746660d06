// SPDX-License-Identifier: MIT
#pragma once
/// `pelletdem sweep` and `pelletdem calibrate`: the commands over the sweep engine, local
/// (--jobs) or spread over MPI ranks (mpirun -n K).
#include <string>
#include <vector>

namespace pelletdem::cli {

struct SweepOptions {
  std::string file;
  std::string out;
  int jobs = 1;
  int threads = 1;
  bool quiet = false;
  std::vector<std::string> reuse;  ///< earlier sweep/calibration directories (--reuse)
};

int run_sweep(const SweepOptions& options);
int run_calibrate(const SweepOptions& options);

}  // namespace pelletdem::cli
