// SPDX-License-Identifier: MIT
#include "pelletdem/integrator.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "pelletdem/orientation_kernel.hpp"

namespace pelletdem {
namespace {

// Particles per chunk of kick_drift with orientations: the orientation kernel's range, a split
// the results do not depend on (each particle's update is its own).
constexpr std::size_t kChunk = 1024;

/// The half kick of particle i: v += dt/(2m)·F, w += dt/(2I)·T (half = dt/2).
inline void kick_one(ParticleStore& p, std::ptrdiff_t i, double half) {
  p.velocity[i] += (half * p.inv_mass[i]) * p.force[i];
  p.angular_velocity[i] += (half * p.inv_inertia[i]) * p.torque[i];
}

}  // namespace

void kick(ParticleStore& p, double dt) {
  const double half = 0.5 * dt;
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static) if (n > 2048)
  for (std::ptrdiff_t i = 0; i < n; ++i) kick_one(p, i, half);
}

namespace {

/// Kick, drift, load reset and displacement test of particles [begin, end): one loop without a
/// branch for each of the four cases. Returns 1 if a watched particle moved past the limit.
template <bool Weightless, bool Watched>
int drift_range(ParticleStore& p, std::size_t begin, std::size_t end, double dt,
                const Vec3& gravity, const DriftWatch& watch) {
  const double half = 0.5 * dt;
  int moved = 0;
  for (std::size_t i = begin; i < end; ++i) {
    kick_one(p, static_cast<std::ptrdiff_t>(i), half);
    p.position[i] += dt * p.velocity[i];
    if constexpr (Weightless) {
      p.force[i].setZero();
    } else {
      p.force[i] = p.mass[i] * gravity;
    }
    p.torque[i].setZero();
    if constexpr (Watched)
      moved |= static_cast<int>((p.position[i] - watch.reference[i]).squaredNorm() > watch.limit2);
  }
  return moved;
}

using DriftRange = int (*)(ParticleStore&, std::size_t, std::size_t, double, const Vec3&,
                           const DriftWatch&);

DriftRange drift_range_for(bool weightless, bool watched) {
  if (weightless) return watched ? &drift_range<true, true> : &drift_range<true, false>;
  return watched ? &drift_range<false, true> : &drift_range<false, false>;
}

}  // namespace

bool kick_drift(ParticleStore& p, double dt, const Vec3& gravity, const DriftWatch& watch) {
  // The kick and the drift in one pass (one parallel region): per particle the same operations
  // as a kick over all particles followed by a drift, then, while the particle's lines are in
  // cache, the load reset of the next evaluation and the displacement test.
  const DriftRange drift =
      drift_range_for(!(gravity.squaredNorm() > 0.0),  // as reset_loads decides
                      watch.reference != nullptr);
  const std::size_t n = p.size();
  int moved = 0;
  if (!p.tracks_orientation()) {
    const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel reduction(| : moved) if (count > 2048)
    {
      // Each thread's contiguous share as schedule(static) deals it (the first n mod T threads
      // one more), so the particles stay on the cores that kick and sum them.
      const auto threads = static_cast<std::size_t>(omp_get_num_threads());
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t q = n / threads, r = n % threads;
      const std::size_t begin = t * q + std::min(t, r), end = begin + q + (t < r ? 1 : 0);
      moved |= drift(p, begin, end, dt, gravity, watch);
    }
    return moved != 0;
  }
  // With orientations: each chunk's particles turn after their drift, through the vectorised
  // kernel (pelletdem/orientation_kernel.hpp).
  const auto chunks = static_cast<std::ptrdiff_t>((n + kChunk - 1) / kChunk);
#pragma omp parallel for schedule(static) reduction(| : moved) if (n > 2048)
  for (std::ptrdiff_t c = 0; c < chunks; ++c) {
    const std::size_t begin = static_cast<std::size_t>(c) * kChunk;
    const std::size_t end = std::min(begin + kChunk, n);
    moved |= drift(p, begin, end, dt, gravity, watch);
    rotate_range(p.orientation.data(), p.angular_velocity.data(), dt, begin, end);
  }
  return moved != 0;
}

}  // namespace pelletdem
