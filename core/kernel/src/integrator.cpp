// SPDX-License-Identifier: MIT
#include "pelletdem/integrator.hpp"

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

void kick_drift(ParticleStore& p, double dt, const Vec3& gravity) {
  // The kick and the drift in one pass (one parallel region): per particle the same operations
  // as a kick over all particles followed by a drift, and then the load reset of the next
  // evaluation while the particle's lines are in cache.
  const double half = 0.5 * dt;
  const bool weightless = gravity.squaredNorm() == 0.0;
  const auto drift = [&](std::size_t i) {
    kick_one(p, static_cast<std::ptrdiff_t>(i), half);
    p.position[i] += dt * p.velocity[i];
    if (weightless) {
      p.force[i].setZero();
    } else {
      p.force[i] = p.mass[i] * gravity;
    }
    p.torque[i].setZero();
  };
  const std::size_t n = p.size();
  if (!p.tracks_orientation()) {
    const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (count > 2048)
    for (std::ptrdiff_t i = 0; i < count; ++i) drift(static_cast<std::size_t>(i));
    return;
  }
  // With orientations: each chunk's particles turn after their drift, through the vectorised
  // kernel (pelletdem/orientation_kernel.hpp).
  const auto chunks = static_cast<std::ptrdiff_t>((n + kChunk - 1) / kChunk);
#pragma omp parallel for schedule(static) if (n > 2048)
  for (std::ptrdiff_t c = 0; c < chunks; ++c) {
    const std::size_t begin = static_cast<std::size_t>(c) * kChunk;
    const std::size_t end = std::min(begin + kChunk, n);
    for (std::size_t i = begin; i < end; ++i) drift(i);
    rotate_range(p.orientation.data(), p.angular_velocity.data(), dt, begin, end);
  }
}

}  // namespace pelletdem
