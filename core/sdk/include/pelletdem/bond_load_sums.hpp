// SPDX-License-Identifier: MIT
#pragma once
/// Bond loads added straight into the particles' force and torque sums, from several threads,
/// with the bits of one thread adding every bond in bond order (docs/theory.md §1.5).
///
/// The bonds are split into contiguous ranges, one per thread, in order. A particle belongs to
/// the range that holds its lowest-numbered bond: that range adds its loads in place; a later
/// range that meets the particle keeps the load aside, and adds its kept loads itself once the
/// range before it has added its own (a chain in range order: range r waits for range r − 1).
/// Each particle therefore receives its bonds' loads in bond order, whatever the number of
/// ranges, with no two ranges writing a particle at the same time and no atomic sums (one flag
/// per range orders the chain), and no bond needs a load slot of its own.
/// With the particles in spatial order, few loads are kept aside (those of the particles whose
/// bonds straddle a range boundary), and they stay in the cache of the thread that kept them
/// (read on another core, their lines would travel there and back each step). The chain was
/// measured on 2 threads only: with many ranges, a late first range wakes the others in turn.
///
/// A range also notes whether one of its bonds broke (BondLoadWriter::note_break), so that the
/// model's serial scan for break records visits only those ranges: a scan over every bond's
/// flag would read, on the first thread, the lines the other threads wrote.
#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "pelletdem/balanced_split.hpp"
#include "pelletdem/set_flags.hpp"
#include "pelletdem/types.hpp"

namespace pelletdem {

/// The particles' sums the bond loads go into, as the kernel hands them to a bond model.
struct BondLoadTarget {
  Vec3* force = nullptr;   ///< N, per particle (added to)
  Vec3* torque = nullptr;  ///< N·m, per particle (added to)
  /// Per particle: the lowest index among its bonds (never read for a particle without bonds).
  const std::uint32_t* lowest_bond = nullptr;
  /// Work the kernel runs beside the bonds, or null: its contact pipeline, which reads the
  /// particles and writes no particle sum (only the contact batches, the contact histories and
  /// the plates' candidate lists). BondLoadSums::run calls beside(beside_data) on the first
  /// thread before that thread's range, so the other threads start their ranges meanwhile; it
  /// calls it on every run, and the kernel's does its work once an evaluation (a model with two
  /// runs, or one calling from several threads, gets it done once). A model that sums its loads
  /// otherwise never calls it, and the kernel then runs the work after evaluate.
  void (*beside)(void*) = nullptr;
  void* beside_data = nullptr;
};

/// A load kept aside for a particle that an earlier range owns.
struct DeferredBondLoad {
  Index particle;
  Vec3 force, torque;
};

/// Adds the loads of the bonds of one range, which must come in ascending bond order.
class BondLoadWriter {
 public:
  BondLoadWriter(const BondLoadTarget& target, std::size_t range_begin,
                 std::vector<DeferredBondLoad>& deferred, std::uint8_t& broke)
      : target_(target), begin_(range_begin), deferred_(deferred), broke_(broke) {}

  /// Notes that a bond of this range breaks in this call (its loads are not added):
  /// BondLoadSums::for_each_range_with_breaks then visits the range. Once a range or once a
  /// bond, either way.
  void note_break() { broke_ = 1; }

  /// The loads of one intact bond between α = i and β = j: force fa and torque ma on α,
  /// −fa and mb on β (an exact negation). Inlined into the bond loops (it runs once a bond).
  [[gnu::always_inline]] void add(Index i, Index j, const Vec3& fa, const Vec3& ma,
                                  const Vec3& mb) {
    add_to(i, fa, ma);
    add_to(j, -fa, mb);
  }

  // For a kernel that adds in place itself, through its own restrict pointers (the beam
  // kernel's third pass, which follows add_to below: keep the two alike). A particle p is added
  // in place iff target().lowest_bond[p] >= range_begin(); defer() is for the others only
  // (deferring an owned particle would break its bond order).
  const BondLoadTarget& target() const { return target_; }
  std::size_t range_begin() const { return begin_; }
  [[gnu::noinline]] void defer(Index p, const Vec3& f, const Vec3& t) {
    assert(target_.lowest_bond[p] < begin_);
    deferred_.push_back(DeferredBondLoad{p, f, t});
  }

 private:
  [[gnu::always_inline]] void add_to(Index p, const Vec3& f, const Vec3& t) {
    if (target_.lowest_bond[p] >= begin_) [[likely]] {
      target_.force[p] += f;
      target_.torque[p] += t;
    } else {
      defer(p, f, t);
    }
  }

  BondLoadTarget target_;  // five pointers, by value
  std::size_t begin_;
  std::vector<DeferredBondLoad>& deferred_;
  std::uint8_t& broke_;  // this range's flag in BondLoadSums (cleared before the ranges start)
};

/// The split of [0, n) into ranges and the loads kept aside; a bond model keeps one, so the
/// kept-aside lists keep their memory from step to step.
class BondLoadSums {
 public:
  /// Calls body(writer, begin, end) for one contiguous range per thread (one range for a
  /// single granule, or when called inside a parallel region), each range a multiple of
  /// `granule` bonds but the last; body adds the loads of its range's bonds through `writer`,
  /// in bond order. Each range then adds its kept-aside loads, after the range before it has
  /// added its own. The boundaries follow the ranges' bond times (the kept loads not included)
  /// from call to call (BalancedSplit), which changes no result.
  template <class Body>
  void run(const BondLoadTarget& target, std::size_t n, std::size_t granule, Body&& body) {
    const std::size_t g = std::max<std::size_t>(granule, 1);
    [[maybe_unused]] const std::size_t granules = (n + g - 1) / g;
    std::size_t ranges = 1;
#if defined(_OPENMP)
    if (granules > 1 && !omp_in_parallel())
      ranges = std::min(granules, static_cast<std::size_t>(omp_get_max_threads()));
#endif
    if (deferred_.size() < ranges) deferred_.resize(ranges);
    // Cleared here, on one thread: a range writes its flag only where a bond breaks.
    broke_.assign(ranges, 0);
    bounds_.assign(ranges + 1, n);
    bounds_[0] = 0;
    if (ranges == 1) {
      if (target.beside) target.beside(target.beside_data);
      deferred_[0].clear();
      BondLoadWriter writer(target, 0, deferred_[0], broke_[0]);
      if (n > 0) body(writer, std::size_t{0}, n);
      return;  // one range owns every particle: nothing was kept aside
    }
#if defined(_OPENMP)
    split_.prepare(n, g, ranges);
    for (std::size_t r = 1; r < ranges; ++r) bounds_[r] = split_.begin(r);
    started_.assign(ranges, 0.0);
    finished_.assign(ranges, 0.0);
    // Times on one clock for all threads (steady_clock is one clock for the whole process).
    using Clock = std::chrono::steady_clock;
    const Clock::time_point region_start = Clock::now();
    const auto since_start = [&] {
      return std::chrono::duration<double>(Clock::now() - region_start).count();
    };
    bool measured = true;
    errors_.assign(ranges, nullptr);  // rethrown after the region: none may leave it
    added_.assign(kFlagStride * ranges, 0);
#pragma omp parallel num_threads(static_cast <int>(ranges))
    {
      // A team smaller than asked for runs the missing ranges on its threads, in turn (and
      // their times, which then mix ranges, move no boundary). Each thread takes its ranges in
      // ascending order and a range waits only for the one before it, so the chain below cannot
      // deadlock.
      const auto team = static_cast<std::size_t>(omp_get_num_threads());
      if (omp_get_thread_num() == 0 && team < ranges) measured = false;
      for (auto r = static_cast<std::size_t>(omp_get_thread_num()); r < ranges; r += team) {
        try {
          // The first range starts after the beside work, whose time its finish then holds.
          if (r == 0 && target.beside) target.beside(target.beside_data);
          started_[r] = since_start();
          deferred_[r].clear();
          BondLoadWriter writer(target, split_.begin(r), deferred_[r], broke_[r]);
          if (split_.begin(r) < split_.end(r)) body(writer, split_.begin(r), split_.end(r));
        } catch (...) {
          errors_[r] = std::current_exception();
        }
        finished_[r] = since_start();
        // The kept loads go to particles of earlier ranges: added once range r − 1 has added
        // its own (after its bonds), so in range order. Flagged even after an error, so that no
        // later range waits forever (run() then rethrows, and the sums are left part-added, as
        // an error in a body leaves them anyway).
        if (r > 0) {
          // wait() returns once the flag is no longer 0 (it re-checks after a spurious wake).
          std::atomic_ref<std::uint32_t>(added_[kFlagStride * (r - 1)])
              .wait(0, std::memory_order_acquire);
          for (const DeferredBondLoad& d : deferred_[r]) {
            target.force[d.particle] += d.force;
            target.torque[d.particle] += d.torque;
          }
        }
        if (r + 1 < ranges) {  // the last range's flag has no waiter
          std::atomic_ref<std::uint32_t> done(added_[kFlagStride * r]);
          done.store(1, std::memory_order_release);
          done.notify_all();
        }
      }
    }
    for (const std::exception_ptr& e : errors_)
      if (e) std::rethrow_exception(e);
    if (measured) split_.record(started_.data(), finished_.data());
#endif
  }

  /// The boundaries the last parallel call used (the next call's have moved by its times).
  const BalancedSplit& split() const {
    return split_;
  }

  /// Calls visit(begin, end) for each range of the last run() whose body called note_break, in
  /// range order (so a scan of each visited range in ascending order visits bonds in order).
  template <class Visit>
  void for_each_range_with_breaks(Visit&& visit) const {
    for (std::size_t r = 0; r < broke_.size(); ++r)
      if (broke_[r] != 0) visit(bounds_[r], bounds_[r + 1]);
  }

  /// Calls visit(b), in bond order, for each bond b of the last run() whose flag is set
  /// (`flags`: one per bond of that run), scanning only the ranges that noted a break. Debug
  /// builds check that no set flag lies in a range that did not note one.
  template <class Visit>
  void for_each_flagged_bond(const std::uint8_t* flags, Visit&& visit) const {
    [[maybe_unused]] std::size_t visited = 0;
    for_each_range_with_breaks([&](std::size_t begin, std::size_t end) {
      for_each_set_flag(flags + begin, end - begin, [&](std::size_t k) {
        ++visited;
        visit(begin + k);
      });
    });
    assert(visited == count_set_flags(flags, bounds_.back()));
  }

 private:
  std::vector<std::vector<DeferredBondLoad>> deferred_;
  BalancedSplit split_;
  std::vector<double> started_, finished_;  // s, per range, from the start of the region
  std::vector<std::exception_ptr> errors_;  // per range, what its body threw
  // Per range, set once it has added its kept loads; kFlagStride apart, so that no two share a
  // cache line.
  static constexpr std::size_t kFlagStride = 64 / sizeof(std::uint32_t);
  std::vector<std::uint32_t> added_;
  std::vector<std::uint8_t> broke_;  // per range of the last run: a bond broke
  std::vector<std::size_t> bounds_;  // the last run's ranges: [bounds_[r], bounds_[r + 1])
};

}  // namespace pelletdem
