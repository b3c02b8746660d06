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

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny engine for per-item streams keyed by a hash.
class SplitMix64 {
 public:
  using result_type = std::uint64_t;
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t operator()() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

/// Mixes a value into a running hash (SplitMix64 finaliser).
inline std::uint64_t hash_combine(std::uint64_t h, std::uint64_t v) {
  return SplitMix64(h ^ v)();
}

template <class Engine>
class BasicRng {
 public:
  explicit BasicRng(std::uint64_t seed) : engine_(seed) {}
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
  Engine engine_;
};

/// Sequential stream from the scenario seed.
using Rng = BasicRng<std::mt19937_64>;
/// Short stream keyed by a hash (e.g. of a bond's geometry), independent of processing order.
using KeyedRng = BasicRng<SplitMix64>;

}  // namespace pelletdem
