// SPDX-License-Identifier: MIT
// The balanced split (pelletdem/balanced_split.hpp), fed synthetic times: it starts even, moves
// its boundaries until the ranges finish together (to within a granule's cost), never empties
// a range or lets one grow or shrink by more than a sixteenth in a call, and starts again even
// when the work changes.
#include <catch2/catch.hpp>
#include <pelletdem/balanced_split.hpp>
#include <vector>

using namespace pelletdem;

namespace {

/// Seconds per item: `slow` for the items below `slow_end`, 1e-9 for the others.
struct CostModel {
  double slow;
  std::size_t slow_end;
  double of(std::size_t begin, std::size_t end) const {
    double t = 0.0;
    for (std::size_t i = begin; i < end; ++i) t += i < slow_end ? slow : 1e-9;
    return t;
  }
};

/// One call: the ranges start at `lag` (the later threads wake later) and run their items.
void call(BalancedSplit& split, const CostModel& cost, double lag = 0.0) {
  const std::size_t ranges = split.ranges();
  std::vector<double> started(ranges), finished(ranges);
  for (std::size_t r = 0; r < ranges; ++r) {
    started[r] = r > 0 ? lag : 0.0;
    finished[r] = started[r] + cost.of(split.begin(r), split.end(r));
  }
  split.record(started.data(), finished.data());
}

}  // namespace

TEST_CASE("The balanced split starts even and covers every item in whole granules", "[split]") {
  BalancedSplit split;
  split.prepare(1000, 8, 2);  // 125 granules: 62.5 each, the boundary rounded to 63
  REQUIRE(split.ranges() == 2);
  CHECK(split.begin(0) == 0);
  CHECK(split.end(0) == 504);
  CHECK(split.begin(1) == 504);
  CHECK(split.end(1) == 1000);
  split.prepare(10, 4, 3);  // 3 granules, one each; the last range is short
  CHECK(split.end(0) == 4);
  CHECK(split.end(1) == 8);
  CHECK(split.end(2) == 10);
}

TEST_CASE("The balanced split moves until the ranges finish together", "[split]") {
  for (const std::size_t ranges : {std::size_t{2}, std::size_t{3}}) {
    INFO(ranges << " ranges");
    // The first quarter of the items costs three times as much as the rest.
    const std::size_t n = 24000, granule = 64;
    const CostModel cost{3e-9, n / 4};
    BalancedSplit split;
    for (int k = 0; k < 200; ++k) {
      split.prepare(n, granule, ranges);
      call(split, cost, 2e-7);
    }
    split.prepare(n, granule, ranges);
    double earliest = 1e9, latest = 0.0;
    for (std::size_t r = 0; r < ranges; ++r) {
      const double finish = (r > 0 ? 2e-7 : 0.0) + cost.of(split.begin(r), split.end(r));
      earliest = std::min(earliest, finish);
      latest = std::max(latest, finish);
      CHECK(split.end(r) > split.begin(r));
      CHECK(split.begin(r) % granule == 0);
    }
    CHECK(split.end(ranges - 1) == n);
    // Within the cost of two of the dear granules (each boundary rounds to a granule).
    CHECK(latest - earliest <= 2.0 * granule * 3e-9);
    // The first range, which holds the dear items, ends up with fewer items than an even share.
    CHECK(split.end(0) < n / ranges - granule);
  }
}

TEST_CASE("A stalled range shrinks by at most a sixteenth a call and keeps a granule", "[split]") {
  const std::size_t n = 64 * 160, granule = 64;  // 160 granules
  BalancedSplit split;
  split.prepare(n, granule, 2);
  const std::size_t even = split.begin(1);
  // Range 1 was descheduled for a second: far later than any balance could mend in one call.
  std::vector<double> started{0.0, 0.0}, finished{1e-4, 1.0};
  split.record(started.data(), finished.data());
  split.prepare(n, granule, 2);
  CHECK(split.begin(1) == even + n / 16);
  for (int k = 0; k < 40; ++k) {
    split.record(started.data(), finished.data());
    split.prepare(n, granule, 2);
  }
  CHECK(split.end(1) - split.begin(1) == granule);  // one granule left, so it is measured again
  // Nothing measured (zero times): the boundaries stay.
  const std::size_t before = split.begin(1);
  std::vector<double> zero{0.0, 0.0};
  split.record(zero.data(), zero.data());
  split.prepare(n, granule, 2);
  CHECK(split.begin(1) == before);
  // New work (another item count, granule or range count) starts even again.
  split.prepare(n + 1, granule, 2);
  CHECK(split.begin(1) == granule * 81);  // 161 granules: 80.5 each, rounded up
  split.prepare(n, granule, 2);
  CHECK(split.begin(1) == even);
}
