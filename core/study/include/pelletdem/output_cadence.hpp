// SPDX-License-Identifier: MIT
#pragma once
/// When a run writes its VTK frames and force rows (README "Outputs over the real run").
///
/// A compression stops at the force drop and an impact when its fragments separate or rest,
/// often a tenth of the steps their `max_strain` or `max_time` allows, so outputs spaced over that
/// bound would come out far fewer than asked. A thinning cadence keeps the count: it starts at a
/// fine spacing (the bound over 64 times the count) and, whenever 2·count + 1 items are kept,
/// drops every odd one and doubles the spacing. A run ending anywhere past 1/64 of its bound keeps
/// between count + 1 and 2·count items (the first at step 0), evenly spaced in steps; the final
/// state is written beside them. A run whose length is known (a free run to its end time or step
/// count) starts at bound/count and keeps exactly count + 1.
#include <cstdint>

namespace pelletdem {

class ThinningCadence {
 public:
  ThinningCadence() = default;
  /// `count` items asked over at most `bound_steps` steps; `exact`: the run will last the bound.
  ThinningCadence(std::uint64_t count, double bound_steps, bool exact);
  /// An item is due at this step (never with count 0).
  bool due(std::uint64_t step) const { return count_ > 0 && step % every_ == 0; }
  /// Records an item kept at a due step (or the first, at step 0); true when the caller must now
  /// drop the odd items (1, 3, 5, … of those kept): the spacing has doubled.
  bool kept();
  std::uint64_t every() const { return every_; }
  std::uint64_t items() const { return kept_; }

  /// Checkpoints (one field list for both directions: its order is the format).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& c) {
    a.io(c.count_);
    a.io(c.every_);
    a.io(c.kept_);
  }

 private:
  std::uint64_t count_ = 0;
  std::uint64_t every_ = 1;
  std::uint64_t kept_ = 0;
};

}  // namespace pelletdem
