// SPDX-License-Identifier: MIT
// Bond loads added straight into the particles' sums (pelletdem/bond_load_sums.hpp) give the
// bits of the serial loop, which adds every bond in bond order, for any number of ranges and
// threads; and keeping the per-bond loads for output changes no particle's bits.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstring>
#include <limits>
#include <pelletdem/bond_load_sums.hpp>
#include <pelletdem/random.hpp>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "test_support.hpp"

using namespace pelletdem;
using test::same_bits;

namespace {

struct RandomBonds {
  std::vector<Index> first, second;
  std::vector<Vec3> fa, ma, mb;
  std::vector<Vec3> force0, torque0;  // the particles' sums before the bonds (body loads)
  std::vector<std::uint32_t> lowest_bond;

  /// `local`: bonds between nearby indices in ascending order of the lower end, as bonds of a
  /// spatially ordered packing are; otherwise any two particles, in any order.
  RandomBonds(std::size_t particles, std::size_t bonds, bool local, std::uint64_t seed) {
    Rng rng(seed);
    const auto vec = [&](double scale) {
      return Vec3(rng.uniform(-scale, scale), rng.uniform(-scale, scale),
                  rng.uniform(-scale, scale));
    };
    const auto n = static_cast<Index>(particles);
    const auto any = [&] { return static_cast<Index>(rng.uniform(0.0, 1.0) * (n - 1)); };
    for (std::size_t b = 0; b < bonds; ++b) {
      const Index i = local ? static_cast<Index>(b * particles / bonds) : any();
      Index j =
          local ? std::min<Index>(n - 1, i + 1 + static_cast<Index>(rng.uniform(0, 30))) : any();
      if (j == i) j = (i + 1) % n;
      first.push_back(i);
      second.push_back(j);
      fa.push_back(vec(1.0));
      ma.push_back(vec(1e-3));
      mb.push_back(vec(1e-3));
    }
    for (std::size_t p = 0; p < particles; ++p) {
      force0.push_back(vec(1.0));
      torque0.push_back(vec(1e-3));
    }
    lowest_bond.assign(particles, std::numeric_limits<std::uint32_t>::max());
    for (std::size_t b = bonds; b-- > 0;)
      lowest_bond[first[b]] = lowest_bond[second[b]] = static_cast<std::uint32_t>(b);
  }

  /// Every third bond holds no load (broken, or breaking in this step): it is not added.
  bool adds(std::size_t b) const { return b % 3 != 1; }

  void serial(std::vector<Vec3>& force, std::vector<Vec3>& torque) const {
    force = force0;
    torque = torque0;
    for (std::size_t b = 0; b < first.size(); ++b) {
      if (!adds(b)) continue;
      force[first[b]] += fa[b];
      torque[first[b]] += ma[b];
      force[second[b]] -= fa[b];
      torque[second[b]] += mb[b];
    }
  }

  /// Adds bond b's loads through the writer of its range, if it holds.
  void add(BondLoadWriter& writer, std::size_t b) const {
    if (adds(b)) writer.add(first[b], second[b], fa[b], ma[b], mb[b]);
  }

  void in_ranges(BondLoadSums& sums, std::size_t granule, std::vector<Vec3>& force,
                 std::vector<Vec3>& torque) const {
    force = force0;
    torque = torque0;
    const BondLoadTarget target{force.data(), torque.data(), lowest_bond.data()};
    sums.run(target, first.size(), granule,
             [&](BondLoadWriter& writer, std::size_t begin, std::size_t end) {
               for (std::size_t b = begin; b < end; ++b) add(writer, b);
             });
  }
};

/// Busy for the given time (a range's body made slow, without sleeping).
void spin_for(std::chrono::microseconds time) {
  const auto until = std::chrono::steady_clock::now() + time;
  while (std::chrono::steady_clock::now() < until) {
  }
}

}  // namespace

TEST_CASE("Bond loads summed in ranges have the serial loop's bits for any thread count",
          "[bond][determinism][threads]") {
  const int threads_before = omp_get_max_threads();
  for (const bool local : {true, false}) {
    const RandomBonds bonds(500, 1800, local, local ? 3 : 4);
    std::vector<Vec3> force_serial, torque_serial;
    bonds.serial(force_serial, torque_serial);
    REQUIRE(!same_bits(force_serial, bonds.force0));
    BondLoadSums sums;  // one object over every case: its kept-aside lists are reused
    for (const std::size_t granule : {std::size_t{1}, std::size_t{7}, std::size_t{512}}) {
      for (const int threads : {1, 2, 3, 5}) {
        INFO((local ? "local" : "random")
             << " bonds, granule " << granule << ", " << threads << " threads");
        omp_set_num_threads(threads);
        std::vector<Vec3> force, torque;
        bonds.in_ranges(sums, granule, force, torque);
        CHECK(same_bits(force, force_serial));
        CHECK(same_bits(torque, torque_serial));
      }
    }
    // Called from inside a parallel region (a caller that runs models side by side): one range
    // per call, with the serial bits.
    omp_set_num_threads(3);
    std::vector<std::vector<Vec3>> force(2), torque(2);
#pragma omp parallel num_threads(2)
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      BondLoadSums own;
      bonds.in_ranges(own, 7, force[t], torque[t]);
    }
    for (std::size_t t = 0; t < 2; ++t) {
      CHECK(same_bits(force[t], force_serial));
      CHECK(same_bits(torque[t], torque_serial));
    }
  }
  omp_set_num_threads(threads_before);
}

TEST_CASE("Keeping the per-bond loads for output changes no particle's bits",
          "[bond][determinism]") {
  Rng rng(8);
  const auto spheres = test::jittered_cube(7, 0.42e-3, 0.2e-3, rng, [&](const Vec3&) {
    return Vec3(2.0 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
  });
  for (const std::string model : {"timoshenko_beam", "parallel_bond"}) {
    INFO("bond model " << model);
    const auto doc = test::bonded_scenario(spheres, 1.2, {{"breakage", true}}, model);
    auto kept = test::build(doc), not_kept = test::build(doc);
    kept->keep_bond_loads(true);
    not_kept->keep_bond_loads(false);  // the test scenario writes frames, so it keeps them
    REQUIRE(kept->bonds.size() > 600);
    for (int n = 0; n < 1500; ++n) {
      kept->step();
      not_kept->step();
    }
    CHECK(kept->breaks.size() > 10);
    CHECK(kept->breaks.size() == not_kept->breaks.size());
    CHECK(same_bits(kept->particles.position, not_kept->particles.position));
    CHECK(same_bits(kept->particles.velocity, not_kept->particles.velocity));
    CHECK(same_bits(kept->particles.angular_velocity, not_kept->particles.angular_velocity));
    CHECK(not_kept->bonds.force_on_first.empty());
    REQUIRE(kept->bonds.force_on_first.size() == kept->bonds.size());
    // The kept loads are the step's: at least one intact bond carries a load.
    double largest = 0.0;
    for (std::size_t b = 0; b < kept->bonds.size(); ++b)
      if (kept->bonds.intact()[b])
        largest = std::max(largest, kept->bonds.force_on_first[b].norm());
    CHECK(largest > 0.0);
  }
}

TEST_CASE("Bond loads keep the serial loop's bits while the split follows uneven ranges",
          "[bond][determinism][threads]") {
  // The first third of the bonds costs a microsecond each: the split moves from call to call
  // (BalancedSplit), and each call must still give the serial bits.
  const int threads_before = omp_get_max_threads();
  const RandomBonds bonds(500, 1800, true, 12);
  std::vector<Vec3> force_serial, torque_serial;
  bonds.serial(force_serial, torque_serial);
  omp_set_num_threads(2);
  BondLoadSums sums;
  std::set<std::size_t> splits;  // where range 1 began, over the calls
  std::size_t even = 0;
  for (int call = 0; call < 30; ++call) {
    std::vector<Vec3> force = bonds.force0, torque = bonds.torque0;
    const BondLoadTarget target{force.data(), torque.data(), bonds.lowest_bond.data()};
    sums.run(target, bonds.first.size(), 16,
             [&](BondLoadWriter& writer, std::size_t begin, std::size_t end) {
               for (std::size_t b = begin; b < end; ++b) {
                 if (b < 600) spin_for(std::chrono::microseconds(1));
                 bonds.add(writer, b);
               }
             });
    if (call == 0) even = sums.split().begin(1);
    splits.insert(sums.split().begin(1));
    INFO("call " << call);
    REQUIRE(same_bits(force, force_serial));
    REQUIRE(same_bits(torque, torque_serial));
  }
  omp_set_num_threads(threads_before);
  CHECK(even == 16 * 57);  // 113 granules of 16: the first call split them 56.5 : 56.5, rounded up
  // Which way the split went depends on the machine's load (a descheduled thread looks slow);
  // test_balanced_split.cpp checks the moves on given times. That it moved, so that the bits
  // above held under more than one split, does not: from the even split the first call's ranges
  // hold about 600 µs and 0 of work. (A runtime that gives a smaller team than asked moves
  // nothing: its times mix ranges.)
  if (!omp_get_dynamic()) CHECK(splits.size() > 1);
}

TEST_CASE(
    "The work beside the bonds runs once a call, on the first thread, and its error and a "
    "range's leave run()",
    "[bond][threads]") {
  const int threads_before = omp_get_max_threads();
  const RandomBonds bonds(500, 1800, true, 13);
  std::vector<Vec3> force_serial, torque_serial;
  bonds.serial(force_serial, torque_serial);
  struct Beside {
    int calls = 0;
    int thread = -1;
    bool fail = false;
  };
  const auto beside = [](void* data) {
    auto* b = static_cast<Beside*>(data);
    ++b->calls;
    b->thread = omp_get_thread_num();
    if (b->fail) throw std::runtime_error("the contacts failed");
  };
  BondLoadSums sums;
  for (const int threads : {1, 2, 3}) {
    INFO(threads << " threads");
    omp_set_num_threads(threads);
    Beside task;
    for (int call = 0; call < 3; ++call) {
      std::vector<Vec3> force = bonds.force0, torque = bonds.torque0;
      const BondLoadTarget target{force.data(), torque.data(), bonds.lowest_bond.data(), beside,
                                  &task};
      sums.run(target, bonds.first.size(), 16,
               [&](BondLoadWriter& writer, std::size_t begin, std::size_t end) {
                 for (std::size_t b = begin; b < end; ++b) bonds.add(writer, b);
               });
      CHECK(same_bits(force, force_serial));
      CHECK(same_bits(torque, torque_serial));
    }
    CHECK(task.calls == 3);
    CHECK(task.thread == 0);
    task.fail = true;
    std::vector<Vec3> force = bonds.force0, torque = bonds.torque0;
    const BondLoadTarget target{force.data(), torque.data(), bonds.lowest_bond.data(), beside,
                                &task};
    CHECK_THROWS_WITH(
        sums.run(target, bonds.first.size(), 16, [](BondLoadWriter&, std::size_t, std::size_t) {}),
        "the contacts failed");
    // A range's own error, on a thread other than the first, leaves run() as well.
    if (threads > 1) {
      task.fail = false;
      CHECK_THROWS_WITH(sums.run(target, bonds.first.size(), 16,
                                 [](BondLoadWriter&, std::size_t begin, std::size_t) {
                                   if (begin > 0) throw std::runtime_error("a range failed");
                                 }),
                        "a range failed");
    }
  }
  omp_set_num_threads(threads_before);
}

TEST_CASE("The ranges that note a break are visited in order, with the bounds they ran",
          "[bond][threads]") {
  const int threads_before = omp_get_max_threads();
  const RandomBonds bonds(500, 1800, true, 17);
  BondLoadSums sums;
  // Bonds that "break" in a call: none, one near the start, one near the end, and a few spread
  // out (each range that holds one notes it; the others must not be visited).
  const std::vector<std::vector<std::size_t>> breaking = {{}, {5}, {1790}, {3, 700, 1201, 1799}};
  for (const int threads : {1, 2, 3, 2, 1}) {  // down again: the bounds must shrink too
    omp_set_num_threads(threads);
    for (const auto& broken : breaking) {
      INFO(threads << " threads, " << broken.size() << " breaks");
      std::vector<Vec3> force = bonds.force0, torque = bonds.torque0;
      const BondLoadTarget target{force.data(), torque.data(), bonds.lowest_bond.data()};
      std::vector<std::pair<std::size_t, std::size_t>> ran;  // the ranges the bodies got
      sums.run(target, bonds.first.size(), 16,
               [&](BondLoadWriter& writer, std::size_t begin, std::size_t end) {
#pragma omp critical
                 ran.emplace_back(begin, end);
                 for (const std::size_t b : broken)
                   if (b >= begin && b < end) writer.note_break();
               });
      std::vector<std::size_t> visited;
      std::size_t last_end = 0;
      sums.for_each_range_with_breaks([&](std::size_t begin, std::size_t end) {
        CHECK(begin >= last_end);  // in range order
        last_end = end;
        // A range the bodies ran, holding at least one of the breaking bonds.
        CHECK(std::find(ran.begin(), ran.end(), std::make_pair(begin, end)) != ran.end());
        for (const std::size_t b : broken)
          if (b >= begin && b < end) visited.push_back(b);
      });
      // Every breaking bond lies in a visited range, and no range without one was visited.
      CHECK(visited.size() == broken.size());
      std::size_t ranges_with_breaks = 0;
      for (const auto& [begin, end] : ran) {
        bool has = false;
        for (const std::size_t b : broken) has = has || (b >= begin && b < end);
        ranges_with_breaks += has ? 1 : 0;
      }
      if (threads > 1) CHECK(ran.size() > 1);  // the ranges really split the bonds
      std::size_t visits = 0;
      sums.for_each_range_with_breaks([&](std::size_t, std::size_t) { ++visits; });
      CHECK(visits == ranges_with_breaks);
      // The flagged bonds of those ranges, in bond order: exactly the breaking ones.
      std::vector<std::uint8_t> flags(bonds.first.size(), 0);
      for (const std::size_t b : broken) flags[b] = 1;
      std::vector<std::size_t> flagged;
      sums.for_each_flagged_bond(flags.data(), [&](std::size_t b) { flagged.push_back(b); });
      CHECK(flagged == broken);
    }
  }
  omp_set_num_threads(threads_before);
}

TEST_CASE("Kept-aside loads keep the serial bits when the later ranges finish first",
          "[bond][determinism][threads]") {
  // Bonds between any two particles, so that a particle receives kept loads from several later
  // ranges; each range is held back by a time that falls with its position, so the later ranges
  // finish their bonds first and must wait their turn (range r adds its kept loads after r − 1).
  const int threads_before = omp_get_max_threads();
  const RandomBonds bonds(300, 2400, false, 23);
  std::vector<Vec3> force_serial, torque_serial;
  bonds.serial(force_serial, torque_serial);
  const auto n = static_cast<double>(bonds.first.size());
  for (const int threads : {3, 5}) {
    omp_set_num_threads(threads);
    BondLoadSums sums;
    std::vector<int> ranges_of_thread(static_cast<std::size_t>(threads), 0);
    for (int call = 0; call < 20; ++call) {
      INFO(threads << " threads, call " << call);
      std::vector<Vec3> force = bonds.force0, torque = bonds.torque0;
      const BondLoadTarget target{force.data(), torque.data(), bonds.lowest_bond.data()};
      sums.run(target, bonds.first.size(), 16,
               [&](BondLoadWriter& writer, std::size_t begin, std::size_t end) {
                 if (call == 0) {
#pragma omp atomic
                   ++ranges_of_thread[static_cast<std::size_t>(omp_get_thread_num())];
                 }
                 spin_for(std::chrono::microseconds(
                     static_cast<long>(400.0 * (1.0 - static_cast<double>(begin) / n))));
                 for (std::size_t b = begin; b < end; ++b) bonds.add(writer, b);
               });
      REQUIRE(same_bits(force, force_serial));
      REQUIRE(same_bits(torque, torque_serial));
    }
    // Under a thread limit (the bond_ranges_small_team test), a thread ran several ranges.
    if (omp_get_thread_limit() < threads)
      CHECK(*std::max_element(ranges_of_thread.begin(), ranges_of_thread.end()) > 1);
  }
  omp_set_num_threads(threads_before);
}
