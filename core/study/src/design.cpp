// SPDX-License-Identifier: MIT
#include "pelletdem/design.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "pelletdem/random.hpp"

namespace pelletdem {
namespace {

constexpr int kBits = 32;

struct Primitive {
  int degree;                      // s
  std::uint32_t coefficients;      // a: the inner coefficients of the primitive polynomial
  std::array<std::uint32_t, 6> m;  // initial direction integers m_1..m_s (odd, m_k < 2^k)
};

// Joe & Kuo (2008), new-joe-kuo-6.21201, dimensions 2 to 16 (dimension 1 is van der Corput).
constexpr std::array<Primitive, kMaxSobolDimensions - 1> kPrimitives{{
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
}};

std::array<std::uint32_t, kBits> direction_numbers(int dimension) {
  std::array<std::uint32_t, kBits> v{};
  if (dimension == 0) {
    for (int k = 0; k < kBits; ++k) v[k] = 1u << (kBits - 1 - k);
    return v;
  }
  const Primitive& p = kPrimitives[dimension - 1];
  const int s = p.degree;
  for (int k = 0; k < s; ++k) v[k] = p.m[k] << (kBits - 1 - k);
  for (int k = s; k < kBits; ++k) {
    std::uint32_t x = v[k - s] ^ (v[k - s] >> s);
    for (int j = 1; j < s; ++j)
      if ((p.coefficients >> (s - 1 - j)) & 1u) x ^= v[k - j];
    v[k] = x;
  }
  return v;
}

int lowest_zero_bit(std::uint64_t i) {
  int c = 0;
  while (i & 1u) {
    i >>= 1;
    ++c;
  }
  return c;
}

}  // namespace

DesignPoints sobol_design(std::size_t n, int dimensions, std::uint64_t seed) {
  if (dimensions < 1 || dimensions > kMaxSobolDimensions)
    throw std::invalid_argument("Sobol' design: 1 to 16 dimensions, not " +
                                std::to_string(dimensions));
  if (n > (std::size_t{1} << kBits)) throw std::invalid_argument("Sobol' design: too many points");
  std::vector<std::array<std::uint32_t, kBits>> v;
  std::vector<std::uint32_t> x(dimensions), shift(dimensions);
  Rng rng(hash_combine(seed, 0x50b01ULL));
  for (int d = 0; d < dimensions; ++d) {
    v.push_back(direction_numbers(d));
    shift[d] = static_cast<std::uint32_t>(rng.next() >> 32);
  }
  DesignPoints points(n, std::vector<double>(dimensions));
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      const int c = lowest_zero_bit(i - 1);
      for (int d = 0; d < dimensions; ++d) x[d] ^= v[d][c];
    }
    for (int d = 0; d < dimensions; ++d)
      points[i][d] = (static_cast<double>(x[d] ^ shift[d]) + 0.5) * 0x1.0p-32;
  }
  return points;
}

DesignPoints latin_hypercube_design(std::size_t n, int dimensions, std::uint64_t seed) {
  DesignPoints points(n, std::vector<double>(dimensions));
  Rng rng(hash_combine(seed, 0x1a71ULL));
  std::vector<std::size_t> strata(n);
  for (int d = 0; d < dimensions; ++d) {
    for (std::size_t i = 0; i < n; ++i) strata[i] = i;
    for (std::size_t i = n; i > 1; --i) {  // Fisher-Yates with our own uniform draw
      const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i));
      std::swap(strata[i - 1], strata[j < i ? j : i - 1]);
    }
    for (std::size_t i = 0; i < n; ++i)
      points[i][d] = (static_cast<double>(strata[i]) + rng.uniform()) / static_cast<double>(n);
  }
  return points;
}

DesignPoints full_grid_design(const std::vector<std::size_t>& levels) {
  std::size_t total = 1;
  for (std::size_t l : levels) {
    if (l == 0) throw std::invalid_argument("grid design: every dimension needs a level");
    total *= l;
  }
  DesignPoints points(total, std::vector<double>(levels.size()));
  for (std::size_t i = 0; i < total; ++i) {
    std::size_t rest = i;
    for (std::size_t d = levels.size(); d-- > 0;) {
      const std::size_t j = rest % levels[d];
      rest /= levels[d];
      points[i][d] =
          levels[d] == 1 ? 0.5 : static_cast<double>(j) / static_cast<double>(levels[d] - 1);
    }
  }
  return points;
}

}  // namespace pelletdem
