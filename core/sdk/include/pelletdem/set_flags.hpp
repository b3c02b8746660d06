// SPDX-License-Identifier: MIT
#pragma once
/// Visiting the few set entries of a long byte column (the bonds that break in a step): the
/// break-record scans of the bond plugins run over every bond of each range that noted a break
/// (BondLoadSums::for_each_flagged_bond), and almost every flag is clear, so eight are
/// tested at a time.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace pelletdem {

/// Calls visit(i) for every i < n with flags[i] != 0, in ascending order.
template <class Visit>
void for_each_set_flag(const std::uint8_t* flags, std::size_t n, Visit&& visit) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t word;
    std::memcpy(&word, flags + i, sizeof word);
    if (word == 0) continue;
    for (std::size_t k = i; k < i + 8; ++k)
      if (flags[k] != 0) visit(k);
  }
  for (; i < n; ++i)
    if (flags[i] != 0) visit(i);
}

/// The number of i < n with flags[i] != 0 (a check of the scans above).
inline std::size_t count_set_flags(const std::uint8_t* flags, std::size_t n) {
  std::size_t count = 0;
  for_each_set_flag(flags, n, [&](std::size_t) { ++count; });
  return count;
}

}  // namespace pelletdem
