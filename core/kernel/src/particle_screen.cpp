// SPDX-License-Identifier: MIT
#include "pelletdem/particle_screen.hpp"

namespace pelletdem {

ParticleScreen screen_particles(const ParticleStore& p, const std::uint8_t* removed,
                                std::size_t removed_count, const Vec3& lo, const Vec3& hi,
                                double dt) {
  const auto n = static_cast<std::ptrdiff_t>(p.size());
  const auto counted = static_cast<std::ptrdiff_t>(removed_count);
  // The exact check flags |v|·dt > r/2; this flags a little more (relative rounding ~1e-16).
  const double dt2 = dt > 0.0 ? dt * dt : 0.0;
  constexpr double kSlack = 1.0 - 1e-6;
  int outside = 0, unhealthy = 0;
#pragma omp parallel for schedule(static) reduction(| : outside, unhealthy) if (n > 2048)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const int live = static_cast<int>((i < counted ? removed[i] : 0) == 0);
    const Vec3& x = p.position[i];
    const Vec3& v = p.velocity[i];
    const Vec3& w = p.angular_velocity[i];
    const int out = static_cast<int>(x.x() < lo.x()) | static_cast<int>(x.y() < lo.y()) |
                    static_cast<int>(x.z() < lo.z()) | static_cast<int>(x.x() > hi.x()) |
                    static_cast<int>(x.y() > hi.y()) | static_cast<int>(x.z() > hi.z());
    // A sum of the nine values is finite only if each is (or it overflows: flagged, harmless).
    const double sum = x.x() + x.y() + x.z() + v.x() + v.y() + v.z() + w.x() + w.y() + w.z();
    const int non_finite = static_cast<int>(!(sum * 0.0 == 0.0));
    const double r = p.radius[i];
    const int fast = static_cast<int>(v.squaredNorm() * dt2 > 0.25 * r * r * kSlack);
    outside |= live & out;
    unhealthy |= live & (out | non_finite | fast);
  }
  return ParticleScreen{outside != 0, unhealthy != 0};
}

}  // namespace pelletdem
