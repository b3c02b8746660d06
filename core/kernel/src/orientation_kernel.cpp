// SPDX-License-Identifier: MIT
//
// The integrator's orientation step (pelletdem/orientation_kernel.hpp; docs/theory.md §1.2):
//   q ← normalise(q + (0, h) ⊗ q),  h = tan(|ω|Δt/2)/|ω| · ω ≈ (Δt/2)(1 + x²/3) ω,
//   x² = (Δt/2)²|ω|²;  normalised, (1, h) turns by 2 atan|h|, so h's length tan(|ω|Δt/2)
//   makes the angle exact; the fifth-order tan errs by (4/15)(|ω|Δt/2)⁵ per step, below
//   rounding for any stable step, with no trigonometric call.
// A division, a square root and a reciprocal per particle, over whole vectors. Built with
// -ffp-contract=off and -fno-math-errno (core/CMakeLists.txt), like the other kernels.
#include "pelletdem/orientation_kernel.hpp"

#include <cmath>

namespace pelletdem {
namespace {

struct RotateArgs {
  Quaternion* orientation;
  const Vec3* angular_velocity;
  double dt;
};

[[gnu::always_inline]] inline void rotate_body(const RotateArgs& a, std::size_t begin,
                                               std::size_t end) {
  double* const __restrict qd = &a.orientation[0].w;  // w, x, y, z per particle
  const double* const __restrict wd = a.angular_velocity[0].data();
  const double half = 0.5 * a.dt;
#pragma GCC ivdep
  for (std::size_t i = begin; i < end; ++i) {
    const double wx = wd[3 * i], wy = wd[3 * i + 1], wz = wd[3 * i + 2];
    const double qw = qd[4 * i], qx = qd[4 * i + 1], qy = qd[4 * i + 2], qz = qd[4 * i + 3];
    const double x2 = half * half * (wx * wx + wy * wy + wz * wz);  // Eigen's squaredNorm order
    const double scale = half * (1.0 + x2 / 3.0);
    const double hx = scale * wx, hy = scale * wy, hz = scale * wz;
    const double nw = qw - (hx * qx + hy * qy + hz * qz);
    const double nx = qx + (hx * qw + hy * qz - hz * qy);
    const double ny = qy + (hy * qw + hz * qx - hx * qz);
    const double nz = qz + (hz * qw + hx * qy - hy * qx);
    const double inv = 1.0 / std::sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
    qd[4 * i] = nw * inv;
    qd[4 * i + 1] = nx * inv;
    qd[4 * i + 2] = ny * inv;
    qd[4 * i + 3] = nz * inv;
  }
}

}  // namespace

void rotate_range(KernelIsa isa, Quaternion* orientation, const Vec3* angular_velocity, double dt,
                  std::size_t begin, std::size_t end) {
  KernelVariants<RotateArgs, rotate_body>::run(isa, RotateArgs{orientation, angular_velocity, dt},
                                               begin, end);
}

void rotate_range(Quaternion* orientation, const Vec3* angular_velocity, double dt,
                  std::size_t begin, std::size_t end) {
  static const KernelIsa isa = best_kernel_isa();
  rotate_range(isa, orientation, angular_velocity, dt, begin, end);
}

}  // namespace pelletdem
