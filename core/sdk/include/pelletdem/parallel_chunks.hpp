// SPDX-License-Identifier: MIT
#pragma once
/// The heaviest per-step loops (the bond kernel, the bond-load sums, the contact kernel) run as
/// fixed chunks handed out to the threads as they come free. Every chunk writes only its own
/// entries, so which thread runs which chunk changes no result. With a static split, a thread
/// slowed by another process on its core held the whole team at each loop's end (docs/
/// performance.md, "Round two, sixth session"). The hand-out is OpenMP's guided schedule: large
/// chunks first (each thread's first grab is about its static share, so a thread keeps most of
/// the data it had), then single chunks to even out the end. A plain one-at-a-time hand-out
/// measured slower than the static split: it moves every chunk's particles between the cores.
#include <algorithm>
#include <cstddef>

namespace pelletdem {

/// Calls run(begin, end) for the chunks [k·chunk, min((k+1)·chunk, n)) of [0, n), over the
/// OpenMP threads when there is more than one chunk; run must write nothing another chunk reads
/// or writes, and must not depend on which thread runs it.
template <class Run>
void for_each_chunk(std::size_t n, std::size_t chunk, Run&& run) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
#pragma omp parallel for schedule(guided) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t begin = c * chunk;
    run(begin, std::min(begin + chunk, n));
  }
}

}  // namespace pelletdem
