// SPDX-License-Identifier: MIT
#pragma once
/// Per-bond strength limits, paper Eqs. 17–19: σ_X,b = S_X (1 + ζ_X N), N ~ N(0, 1).
/// The paper states the limits lie in [0, 2 S_X] (docs/theory.md §10 (A12)): by default N is
/// redrawn until |ζ N| ≤ 1 (a truncated normal: mean S, std 0.519 S for ζ = 0.8); the option
/// `clamp` clamps S(1 + ζN) to [0, 2S] instead.
#include <algorithm>
#include <cstring>

#include "pelletdem/random.hpp"
#include "pelletdem/types.hpp"

namespace pelletdem {

enum class StrengthTruncation { reject, clamp };

template <class Generator>
double draw_strength(Generator& rng, double mean, double cov, StrengthTruncation mode) {
  if (cov == 0.0) return mean;
  if (mode == StrengthTruncation::clamp)
    return std::clamp(mean * (1.0 + cov * rng.normal()), 0.0, 2.0 * mean);
  for (;;) {
    const double n = rng.normal();
    if (std::abs(cov * n) <= 1.0) return mean * (1.0 + cov * n);
  }
}

/// Seed of a bond's private stream: the scenario seed and the bond's end positions and radii,
/// taken in a canonical (lexicographic) order so renumbering the particles changes nothing.
inline std::uint64_t bond_stream_seed(std::uint64_t seed, const Vec3& xa, double ra, const Vec3& xb,
                                      double rb) {
  const auto bits = [](double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
  };
  const bool a_first =
      std::lexicographical_compare(xa.data(), xa.data() + 3, xb.data(), xb.data() + 3);
  const Vec3& p = a_first ? xa : xb;
  const Vec3& q = a_first ? xb : xa;
  std::uint64_t h = hash_combine(0x70656c6c6574ULL, seed);
  for (int k = 0; k < 3; ++k) h = hash_combine(h, bits(p[k]));
  h = hash_combine(h, bits(a_first ? ra : rb));
  for (int k = 0; k < 3; ++k) h = hash_combine(h, bits(q[k]));
  return hash_combine(h, bits(a_first ? rb : ra));
}

}  // namespace pelletdem
