// SPDX-License-Identifier: MIT
// pelletdem/parallel_chunks.hpp: every index of [0, n) is handed out once, in the fixed chunks
// the results rely on (the chunk boundaries, not the threads, decide what each call sees).
#include <omp.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <pelletdem/parallel_chunks.hpp>
#include <vector>

using namespace pelletdem;

TEST_CASE("for_each_chunk visits every index once, in fixed chunks, on any thread count",
          "[kernel][threads]") {
  for (const int threads : {1, 2, 3, 8}) {
    omp_set_num_threads(threads);
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{255}, std::size_t{256},
                                std::size_t{257}, std::size_t{10000}}) {
      CAPTURE(threads, n);
      constexpr std::size_t kChunk = 256;
      // Written from the worker threads (Catch2's assertions are not thread-safe): each call
      // records itself in its own chunk's entries, and the checks run after the loop.
      const std::size_t chunks = (n + kChunk - 1) / kChunk;
      std::vector<int> calls(chunks, 0);
      std::vector<std::size_t> end_of(chunks, 0);
      std::atomic<int> stray{0};  // calls that are no fixed chunk at all
      for_each_chunk(n, kChunk, [&](std::size_t begin, std::size_t end) {
        if (begin % kChunk != 0 || begin >= n || end > n) {
          stray.fetch_add(1);
          return;
        }
        const std::size_t c = begin / kChunk;
        ++calls[c];  // a chunk run twice at once could race here, but not on two calls in a row
        end_of[c] = end;
      });
      REQUIRE(stray.load() == 0);
      for (std::size_t c = 0; c < chunks; ++c) {
        REQUIRE(calls[c] == 1);
        REQUIRE(end_of[c] == std::min((c + 1) * kChunk, n));
      }
    }
  }
  omp_set_num_threads(1);
}
