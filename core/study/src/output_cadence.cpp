// SPDX-License-Identifier: MIT
#include "pelletdem/output_cadence.hpp"

#include <algorithm>
#include <cmath>

namespace pelletdem {

ThinningCadence::ThinningCadence(std::uint64_t count, double bound_steps, bool exact)
    : count_(count) {
  if (count_ == 0) return;
  // 64 = 2^6: a run that ends after 1/64 of its bound still keeps count + 1 items.
  const double divisor = static_cast<double>(count_) * (exact ? 1.0 : 64.0);
  every_ = static_cast<std::uint64_t>(std::max(1.0, std::floor(bound_steps / divisor)));
}

bool ThinningCadence::kept() {
  ++kept_;
  if (count_ == 0 || kept_ < 2 * count_ + 1) return false;
  kept_ = count_ + 1;  // items 0, 2, 4, …, 2·count remain
  every_ *= 2;
  return true;
}

}  // namespace pelletdem
