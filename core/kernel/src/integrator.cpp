// SPDX-License-Identifier: MIT
#include "pelletdem/integrator.hpp"

#include <cmath>

namespace pelletdem {
namespace {

/// q <- normalise(q + (0, h) ⊗ q) with h = tan(|w|dt/2)/|w| · w, the rotation by |w|·dt about
/// w (world frame): normalised, (1, h) turns by 2·atan|h|, so h's length tan(|w|dt/2) makes the
/// angle exact. tan is taken to fifth order (x + x³/3), an angle error of (4/15)(|w|dt/2)⁵ per
/// step, below rounding for any stable step; no trigonometric call. docs/theory.md §1.2.
inline void rotate(Quaternion& q, const Vec3& w, double dt) {
  const double half = 0.5 * dt;
  const double x2 = half * half * w.squaredNorm();
  const double scale = half * (1.0 + x2 / 3.0);
  const double hx = scale * w.x(), hy = scale * w.y(), hz = scale * w.z();
  const double nw = q.w - (hx * q.x + hy * q.y + hz * q.z);
  const double nx = q.x + (hx * q.w + hy * q.z - hz * q.y);
  const double ny = q.y + (hy * q.w + hz * q.x - hx * q.z);
  const double nz = q.z + (hz * q.w + hx * q.y - hy * q.x);
  const double inv = 1.0 / std::sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
  q = Quaternion{nw * inv, nx * inv, ny * inv, nz * inv};
}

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

void kick_drift(ParticleStore& p, double dt) {
  // The kick and the drift in one pass (one parallel region): per particle the same operations
  // as a kick over all particles followed by a drift.
  const double half = 0.5 * dt;
  const auto n = static_cast<std::ptrdiff_t>(p.size());
  const bool orientation = p.tracks_orientation();
#pragma omp parallel for schedule(static) if (n > 2048)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    kick_one(p, i, half);
    p.position[i] += dt * p.velocity[i];
    if (orientation) rotate(p.orientation[i], p.angular_velocity[i], dt);
  }
}

}  // namespace pelletdem
