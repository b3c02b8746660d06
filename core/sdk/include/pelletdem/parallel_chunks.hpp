// SPDX-License-Identifier: MIT
#pragma once
/// The bond loops of a step (the Timoshenko kernel, the per-particle bond-load sums) run as fixed
/// chunks. Every chunk writes only its own entries, so which thread runs which chunk changes no
/// result. (The contact loops keep `schedule(static)`: through this hand-out the contact-only
/// benchmark ran 7 % slower on 2 threads.)
///
/// Which thread runs which chunk: each thread owns the contiguous share of chunks a static split
/// gives it and runs them from the front, so on a quiet machine every thread touches the same
/// particles and bonds step after step, as with `schedule(static)`. A thread that is done takes
/// the chunks left in the other shares from their back ends. With a plain static split, a thread
/// slowed by another process on its core held the whole team at each loop's end; OpenMP's
/// `guided` and `dynamic` hand-outs even that out but move chunks between the cores every step,
/// and measured slower than the static split on a quiet machine (docs/performance.md, "Round
/// two, sixth session").
#include <algorithm>
#include <atomic>
#include <cassert>
#include <cstddef>
#include <cstdint>
#if defined(_OPENMP)
#include <omp.h>
#endif

namespace pelletdem {

namespace detail {

/// One thread's share of the chunks, [front, back), both ends in one atomic word so the owner
/// (from the front) and a thief (from the back) never take the same chunk.
struct alignas(64) ChunkShare {
  std::atomic<std::uint64_t> ends;  // front in the high 32 bits, back in the low 32 bits

  void reset(std::uint64_t front, std::uint64_t back) {
    ends.store((front << 32) | back, std::memory_order_relaxed);
  }
  /// Takes the first chunk left (from_front) or the last one; false when the share is empty.
  bool take(bool from_front, std::size_t& chunk) {
    std::uint64_t now = ends.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint64_t front = now >> 32, back = now & 0xffffffffu;
      if (front >= back) return false;
      const std::uint64_t next =
          from_front ? ((front + 1) << 32) | back : (front << 32) | (back - 1);
      if (ends.compare_exchange_weak(now, next, std::memory_order_relaxed)) {
        chunk = static_cast<std::size_t>(from_front ? front : back - 1);
        return true;
      }
    }
  }
};

inline constexpr std::size_t kMaxChunkShares = 64;  // larger teams use 64 shares

}  // namespace detail

/// Calls run(begin, end) once for every fixed chunk [k·chunk, min((k+1)·chunk, n)) of [0, n),
/// over the OpenMP threads when there is more than one chunk (see the top of this file). run is
/// called concurrently from several threads: it must write nothing another chunk reads or
/// writes, must not depend on which thread runs it, and must not change captured state of its
/// own (a mutable lambda's members).
template <class Run>
void for_each_chunk(std::size_t n, std::size_t chunk, Run&& run) {
  assert(chunk > 0);
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const auto run_chunk = [&](std::size_t c) {
    const std::size_t begin = c * chunk;
    run(begin, std::min(begin + chunk, n));
  };
#if defined(_OPENMP)
  const auto team = static_cast<std::size_t>(std::max(omp_get_max_threads(), 1));
  if (chunks > 1 && team > 1 && !omp_in_parallel() && chunks <= 0xffffffffu) {
    const std::size_t shares = std::min({team, chunks, detail::kMaxChunkShares});
    detail::ChunkShare share[detail::kMaxChunkShares];
    for (std::size_t s = 0; s < shares; ++s)
      share[s].reset(s * chunks / shares, (s + 1) * chunks / shares);
#pragma omp parallel num_threads(static_cast <int>(shares))
    {
      // A smaller team than asked for (OMP_DYNAMIC) leaves shares without an owner: they are
      // taken from the back like any other.
      const auto self = static_cast<std::size_t>(omp_get_thread_num()) % shares;
      std::size_t c = 0;
      while (share[self].take(true, c)) run_chunk(c);
      for (std::size_t k = 1; k < shares; ++k) {
        detail::ChunkShare& other = share[(self + k) % shares];
        while (other.take(false, c)) run_chunk(c);
      }
    }
    return;
  }
#endif
  for (std::size_t c = 0; c < chunks; ++c) run_chunk(c);
}

}  // namespace pelletdem
