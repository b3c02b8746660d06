// SPDX-License-Identifier: MIT
#pragma once
/// Platform-independent seeded random numbers. std::mt19937_64's sequence is
/// fixed by the C++ standard; the distributions here are written out (the
/// standard library's are implementation-defined), so a seed gives the same
/// numbers with every compiler and library.
#include <cmath>
#include <cstdint>
#include <random>

namespace pelletdem {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal by the Marsaglia polar method (no cached second value: reproducible per call).
  double normal() {
    for (;;) {
      const double u = 2.0 * uniform() - 1.0;
      const double v = 2.0 * uniform() - 1.0;
      const double s = u * u + v * v;
      if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
    }
  }
  std::uint64_t next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace pelletdem
