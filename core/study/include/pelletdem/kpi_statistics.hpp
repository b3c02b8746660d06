// SPDX-License-Identifier: MIT
#pragma once
/// Mean, sample standard deviation and count of a KPI over realisations.
#include <cmath>
#include <vector>

namespace pelletdem {

struct SampleStatistics {
  double mean = 0.0;
  double sd = 0.0;  ///< sample standard deviation (n − 1); 0 for one value
  std::size_t n = 0;
  double cov() const { return mean != 0.0 ? sd / std::fabs(mean) : 0.0; }
};

inline SampleStatistics sample_statistics(const std::vector<double>& x) {
  SampleStatistics s;
  s.n = x.size();
  if (x.empty()) return s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  if (x.size() > 1) {
    double ss = 0.0;
    for (double v : x) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(x.size() - 1));
  }
  return s;
}

}  // namespace pelletdem
