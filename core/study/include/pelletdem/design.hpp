// SPDX-License-Identifier: MIT
#pragma once
/// Designs of experiments on the unit cube [0, 1)^d: the points a sweep or a
/// calibration's screening step runs.
///
/// - Sobol' sequence (Sobol' 1967; Bratley & Fox 1988, Algorithm 659, Gray-code
///   order), direction numbers of Joe & Kuo (2008) for up to 16 dimensions,
///   with a random digital shift (XOR of one seeded 32-bit word per dimension),
///   which keeps the (t, m, s)-net property: the first 2^k points put exactly
///   one point in each interval [j/2^k, (j+1)/2^k) of every coordinate.
/// - Latin hypercube (McKay, Beckman & Conover 1979): each coordinate of n
///   points takes each stratum [j/n, (j+1)/n) once, a uniform draw inside it.
/// Both are deterministic functions of the seed (our own Rng, no library
/// distributions).
#include <cstdint>
#include <vector>

namespace pelletdem {

using DesignPoints = std::vector<std::vector<double>>;  ///< points × dimensions, in [0, 1)

inline constexpr int kMaxSobolDimensions = 16;

/// The first n points of the shifted Sobol' sequence in d ≤ 16 dimensions.
DesignPoints sobol_design(std::size_t n, int dimensions, std::uint64_t seed);

/// A Latin hypercube of n points in d dimensions.
DesignPoints latin_hypercube_design(std::size_t n, int dimensions, std::uint64_t seed);

/// Every combination of the given level counts (the last dimension varies fastest); level j of
/// a dimension with L levels sits at j/(L−1) (0.5 when L = 1), so bounds are included.
DesignPoints full_grid_design(const std::vector<std::size_t>& levels);

}  // namespace pelletdem
