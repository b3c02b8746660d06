// SPDX-License-Identifier: MIT
#pragma once
/// Contiguous ranges of n items, one per thread, whose boundaries follow the measured finish
/// times so that the threads reach the end of the parallel region together
/// (docs/theory.md §1.5; docs/performance.md, "Balanced bond ranges").
///
/// Only the time depends on where the ranges split, never a result: the callers (BondLoadSums)
/// give every item's work to one range and sum in item order whatever the split.
///
/// The update is a damped integral step: each range gives or takes granules in proportion to
/// how much later (or earlier) than the mean it finished, priced at its own measured cost per
/// granule (at least a quarter of the mean, so a range of cheap or broken bonds does not
/// swing). A range keeps at least one granule (so that it is measured again), and no range's
/// step is more than a sixteenth of the granules (a thread descheduled once does not empty its
/// range); the counts are then rescaled to cover every granule, which may stretch a step by a
/// little where the steps do not cancel (three or more ranges, or one at its floor).
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <vector>

namespace pelletdem {

class BalancedSplit {
 public:
  /// Gain of the update: the fraction of the measured imbalance removed per call.
  static constexpr double kGain = 0.25;

  /// The split of n items into `ranges` ranges of whole granules (the last may be shorter):
  /// even at first and whenever n, the granule or the range count changes.
  void prepare(std::size_t n, std::size_t granule, std::size_t ranges) {
    const std::size_t g = std::max<std::size_t>(granule, 1);
    const std::size_t granules = (n + g - 1) / g;
    assert(ranges >= 1 && ranges <= granules);  // (BondLoadSums: one range per granule at most)
    if (n != n_ || g != g_ || ranges != ranges_) {
      n_ = n;
      g_ = g;
      ranges_ = ranges;
      count_.assign(ranges, static_cast<double>(granules) / static_cast<double>(ranges));
    }
    bound_.assign(ranges + 1, 0);
    double at = 0.0;
    for (std::size_t r = 0; r < ranges; ++r) {
      at += count_[r];
      bound_[r + 1] = std::min(n, g * static_cast<std::size_t>(std::llround(at)));
    }
    bound_[ranges] = n;
  }

  /// The split prepare() made last (none before the first prepare).
  std::size_t ranges() const { return ranges_; }
  std::size_t begin(std::size_t r) const { return bound_[r]; }
  std::size_t end(std::size_t r) const { return bound_[r + 1]; }

  /// After a call with the split prepare() made: per range, the seconds from the start of the
  /// region to the start and to the end of its work. Moves the boundaries for the next call.
  void record(const double* started, const double* finished) {
    const std::size_t ranges = ranges_;
    if (ranges < 2) return;
    const auto busy_of = [&](std::size_t r) { return std::max(finished[r] - started[r], 0.0); };
    double busy = 0.0, mean_finish = 0.0;
    for (std::size_t r = 0; r < ranges; ++r) {
      busy += busy_of(r);
      mean_finish += finished[r];
    }
    mean_finish /= static_cast<double>(ranges);
    const double granules = static_cast<double>((n_ + g_ - 1) / g_);
    const double mean_cost = busy / granules;  // s per granule, over all ranges
    if (!(mean_cost > 0.0) || !std::isfinite(mean_cost) || !std::isfinite(mean_finish))
      return;  // nothing measured
    const double max_shift = granules / 16.0;
    double above = 0.0;  // granules above the one each range keeps
    for (std::size_t r = 0; r < ranges; ++r) {
      // Priced per granule of the range's actual size (its last granule may be short).
      const double size = static_cast<double>(bound_[r + 1] - bound_[r]) / static_cast<double>(g_);
      const double own_cost = std::max(busy_of(r) / std::max(size, 1.0), mean_cost / 4.0);
      const double shift =
          std::clamp(-kGain * (finished[r] - mean_finish) / own_cost, -max_shift, max_shift);
      count_[r] = std::max(count_[r] + shift, 1.0);
      above += count_[r] - 1.0;
    }
    // Scaled so that the ranges cover every granule, each keeping its one.
    const double spare = granules - static_cast<double>(ranges);
    for (double& c : count_)
      c = above > 0.0 ? 1.0 + (c - 1.0) * spare / above : granules / static_cast<double>(ranges);
  }

 private:
  std::size_t n_ = 0, g_ = 1, ranges_ = 0;
  std::vector<double> count_;       // granules per range (real; rounded at the boundaries)
  std::vector<std::size_t> bound_;  // items: range r is [bound_[r], bound_[r + 1])
};

}  // namespace pelletdem
