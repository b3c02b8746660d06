// SPDX-License-Identifier: MIT
#pragma once
/// A branch-free select for the vectorised kernels: the compiler keeps a loop with it free of
/// branches, so it vectorises, and the result is the chosen operand bit for bit.
#include <bit>
#include <cstdint>

namespace pelletdem {

/// c ? a : b through a bit mask.
[[gnu::always_inline]] inline double select_bits(bool c, double a, double b) {
  const std::uint64_t mask = std::uint64_t{0} - std::uint64_t{c};
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & mask) |
                               (std::bit_cast<std::uint64_t>(b) & ~mask));
}

}  // namespace pelletdem
