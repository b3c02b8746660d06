// SPDX-License-Identifier: MIT
#include "pelletdem/plate_detection.hpp"

#include <algorithm>
#include <cmath>
#include <pelletdem/kernel_isa.hpp>
#include <pelletdem/kernel_v3.hpp>

namespace pelletdem {
namespace {

constexpr std::size_t kPlateChunk = 1024;  // particles per chunk: fixed, so results cannot
                                           // depend on the thread count

struct OverlapArgs {
  const double* position;  // xyz-interleaved, m
  const double* radius;    // m
  kernel::V3 point, normal;
  double* overlap;  // out: δ_n of particles [begin, end) at [0, end − begin), m
};

/// δ_n = r_i − (x_i − p)·n for a chunk, in the operations and order of Plane::detect (Eigen's
/// dot), vectorised per instruction set.
[[gnu::always_inline]] inline void overlap_body(const OverlapArgs& a, std::size_t begin,
                                                std::size_t end) {
  for (std::size_t i = begin; i < end; ++i)
    a.overlap[i - begin] =
        a.radius[i] - kernel::dot(kernel::load3(a.position, i) - a.point, a.normal);
}
using OverlapKernel = KernelVariants<OverlapArgs, &overlap_body>;

}  // namespace

std::vector<Index> plate_candidates(const ParticleStore& particles, const Plane& plate,
                                    double margin) {
  const std::size_t n = particles.size();
  const std::size_t chunks = (n + kPlateChunk - 1) / kPlateChunk;
  std::vector<Index> out;
  if (chunks == 0) return out;
  std::vector<std::size_t> offset(chunks + 1, 0);  // chunk c's candidates begin at offset[c]
  const auto n_chunks = static_cast<std::ptrdiff_t>(chunks);
  const KernelIsa isa = best_kernel_isa();
  const OverlapArgs proto{particles.position.data()->data(),
                          particles.radius.data(),
                          {plate.point.x(), plate.point.y(), plate.point.z()},
                          {plate.normal.x(), plate.normal.y(), plate.normal.z()},
                          nullptr};
#pragma omp parallel if (n_chunks > 1)
  {
    double delta[kPlateChunk];  // δ_n of the chunk's particles
    OverlapArgs args = proto;
    args.overlap = delta;
#pragma omp for schedule(static)
    for (std::ptrdiff_t cc = 0; cc < n_chunks; ++cc) {
      const auto c = static_cast<std::size_t>(cc);
      const std::size_t i0 = c * kPlateChunk, i1 = std::min(i0 + kPlateChunk, n);
      OverlapKernel::run(isa, args, i0, i1);
      std::size_t count = 0;
      for (std::size_t i = i0; i < i1; ++i) count += delta[i - i0] > -margin;
      offset[c + 1] = count;
    }
#pragma omp single
    {
      for (std::size_t c = 0; c < chunks; ++c) offset[c + 1] += offset[c];
      out.resize(offset[chunks]);
    }  // the barrier: every thread sees the offsets and the sized list
#pragma omp for schedule(static)
    for (std::ptrdiff_t cc = 0; cc < n_chunks; ++cc) {
      const auto c = static_cast<std::size_t>(cc);
      const std::size_t i0 = c * kPlateChunk, i1 = std::min(i0 + kPlateChunk, n);
      OverlapKernel::run(isa, args, i0, i1);
      std::size_t at = offset[c];
      for (std::size_t i = i0; i < i1; ++i)
        if (delta[i - i0] > -margin) out[at++] = static_cast<Index>(i);
    }
  }
  return out;
}

void PlateCandidates::detect(const ParticleStore& p, const Plane& plate, Index wall, double skin,
                             std::uint64_t epoch, const std::vector<std::uint8_t>& skip,
                             WallContactBatch& out) {
  // The plane's allowance is a little under s/2, so rounding cannot close the margin.
  const bool moved = std::abs((plate.point - point_).dot(plate.normal)) > 0.499 * skin;
  if (!valid_ || epoch != epoch_ || p.size() != particles_ || plate.normal != normal_ || moved) {
    candidates_ = plate_candidates(p, plate, 1.5 * skin);
    valid_ = true;
    epoch_ = epoch;
    particles_ = p.size();
    point_ = plate.point;
    normal_ = plate.normal;
    ++searches_;
  }
  const Vec3 n = -plate.normal;
  for (const Index i : candidates_) {
    const double delta = plate.overlap(p, i);  // Plane::detect's test and operations
    if (delta > 0.0 && !(i < skip.size() && skip[i] != 0))
      out.push(i, wall, n, delta, plate.velocity);
  }
}

}  // namespace pelletdem
