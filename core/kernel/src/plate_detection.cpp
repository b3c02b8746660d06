// SPDX-License-Identifier: MIT
#include "pelletdem/plate_detection.hpp"

#include <algorithm>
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

void detect_plates(const ParticleStore& particles, const std::vector<const Plane*>& plates,
                   Index first_wall, const std::vector<std::uint8_t>& skip, WallContactBatch& out) {
  const std::size_t n = particles.size(), n_plates = plates.size();
  const std::size_t chunks = (n + kPlateChunk - 1) / kPlateChunk;
  if (chunks == 0 || n_plates == 0) return;
  const auto skipped = [&](std::size_t i) { return i < skip.size() && skip[i] != 0; };
  // offset[q * chunks + c]: where plate q's contacts in chunk c begin, after the counts.
  std::vector<std::size_t> offset(n_plates * chunks + 1, 0);
  const std::size_t base = out.size();
  const auto n_chunks = static_cast<std::ptrdiff_t>(chunks);
  const KernelIsa isa = best_kernel_isa();
#pragma omp parallel if (n_chunks > 1)
  {
    double delta[kPlateChunk];  // δ_n of the chunk's particles on one plate
    const auto overlaps = [&](std::size_t q, std::size_t i0, std::size_t i1) {
      const Plane& plate = *plates[q];
      const OverlapArgs args{particles.position.data()->data(),
                             particles.radius.data(),
                             {plate.point.x(), plate.point.y(), plate.point.z()},
                             {plate.normal.x(), plate.normal.y(), plate.normal.z()},
                             delta};
      OverlapKernel::run(isa, args, i0, i1);
    };
#pragma omp for schedule(static)
    for (std::ptrdiff_t cc = 0; cc < n_chunks; ++cc) {
      const auto c = static_cast<std::size_t>(cc);
      const std::size_t i0 = c * kPlateChunk, i1 = std::min(i0 + kPlateChunk, n);
      for (std::size_t q = 0; q < n_plates; ++q) {
        overlaps(q, i0, i1);
        std::size_t count = 0;
        for (std::size_t i = i0; i < i1; ++i) count += delta[i - i0] > 0.0 && !skipped(i);
        offset[q * chunks + c + 1] = count;
      }
    }
#pragma omp single
    {
      for (std::size_t k = 0; k + 1 < offset.size(); ++k) offset[k + 1] += offset[k];
      const std::size_t size = base + offset.back();
      out.particle.resize(size);
      out.wall.resize(size);
      out.normal.resize(size);
      out.overlap.resize(size);
      out.wall_velocity.resize(size);
    }  // the barrier: every thread sees the offsets and the sized columns
#pragma omp for schedule(static)
    for (std::ptrdiff_t cc = 0; cc < n_chunks; ++cc) {
      const auto c = static_cast<std::size_t>(cc);
      const std::size_t i0 = c * kPlateChunk, i1 = std::min(i0 + kPlateChunk, n);
      for (std::size_t q = 0; q < n_plates; ++q) {
        const Plane& plate = *plates[q];
        const Vec3 normal = -plate.normal;
        std::size_t at = base + offset[q * chunks + c];
        overlaps(q, i0, i1);
        for (std::size_t i = i0; i < i1; ++i) {
          if (!(delta[i - i0] > 0.0) || skipped(i)) continue;
          out.particle[at] = static_cast<Index>(i);
          out.wall[at] = first_wall + static_cast<Index>(q);
          out.normal[at] = normal;
          out.overlap[at] = delta[i - i0];
          out.wall_velocity[at] = plate.velocity;
          ++at;
        }
      }
    }
  }
}

}  // namespace pelletdem
