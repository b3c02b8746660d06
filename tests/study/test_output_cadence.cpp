// SPDX-License-Identifier: MIT
// The thinning output cadence (output_cadence.hpp): the count asked is kept for a run of unknown
// length, evenly spaced, and a run of known length gets exactly the count.
#include <catch2/catch.hpp>
#include <pelletdem/output_cadence.hpp>
#include <vector>

using pelletdem::ThinningCadence;

namespace {

/// The steps of the items a cadence keeps over `steps` steps (the caller's side of the
/// protocol: item 0 at step 0, then each due step; the odd ones dropped on a thinning).
std::vector<std::uint64_t> kept_steps(ThinningCadence c, std::uint64_t steps) {
  std::vector<std::uint64_t> kept{0};
  c.kept();
  for (std::uint64_t n = 1; n <= steps; ++n) {
    if (!c.due(n)) continue;
    kept.push_back(n);
    if (c.kept()) {
      std::vector<std::uint64_t> even;
      for (std::size_t k = 0; k < kept.size(); k += 2) even.push_back(kept[k]);
      kept = even;
    }
    REQUIRE(c.items() == kept.size());
  }
  return kept;
}

}  // namespace

TEST_CASE("A thinning cadence keeps count+1 to 2·count evenly spaced items, wherever the run ends",
          "[output]") {
  const std::uint64_t count = 40, bound = 1'000'000;
  // Runs ending at 1/64, 1/10, 1/3 and all of the bound (a compression fails anywhere).
  for (std::uint64_t steps : {bound / 64, bound / 10, bound / 3, bound}) {
    const auto kept = kept_steps(ThinningCadence(count, static_cast<double>(bound), false), steps);
    INFO("run of " << steps << " steps: " << kept.size() << " items");
    CHECK(kept.size() >= count + 1);
    CHECK(kept.size() <= 2 * count);
    const std::uint64_t spacing = kept[1] - kept[0];
    for (std::size_t k = 1; k < kept.size(); ++k) CHECK(kept[k] - kept[k - 1] == spacing);
    // Evenly spaced over the run: the last kept item is within one spacing of the end.
    CHECK(steps - kept.back() < spacing);
  }
}

TEST_CASE("A cadence for a run of known length keeps exactly count+1 items and never thins",
          "[output]") {
  const auto kept = kept_steps(ThinningCadence(25, 1000.0, true), 1000);
  CHECK(kept.size() == 26);
  CHECK(kept[1] == 40);
  // Count 0: nothing is ever due.
  ThinningCadence none(0, 1000.0, false);
  for (std::uint64_t n = 0; n < 100; ++n) CHECK(!none.due(n));
}
