// SPDX-License-Identifier: MIT
#pragma once
/// The three-vector of the vectorised plugin kernels: plain doubles, every operation inlined and
/// written out in a fixed order, so the compiler vectorises a loop over contacts or bonds with it
/// and every instruction-set variant rounds the same (built with -ffp-contract=off). Arrays of
/// them are xyz-interleaved (the layout of the ParticleStore's and the batches' Vec3 vectors).
#include <cstddef>

#include "pelletdem/select_bits.hpp"

namespace pelletdem::kernel {

struct V3 {
  double x, y, z;
};
[[gnu::always_inline]] inline V3 operator+(V3 a, V3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
[[gnu::always_inline]] inline V3 operator-(V3 a, V3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
[[gnu::always_inline]] inline V3 operator*(V3 a, double s) {
  return {a.x * s, a.y * s, a.z * s};
}
/// (a.x b.x + a.y b.y) + a.z b.z, the order of Eigen's dot and squaredNorm.
[[gnu::always_inline]] inline double dot(V3 a, V3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
/// The order of Eigen's cross.
[[gnu::always_inline]] inline V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// c ? a : b, componentwise, without a branch.
[[gnu::always_inline]] inline V3 select3(bool c, V3 a, V3 b) {
  return {select_bits(c, a.x, b.x), select_bits(c, a.y, b.y), select_bits(c, a.z, b.z)};
}
/// Entry k of an xyz-interleaved array.
[[gnu::always_inline]] inline V3 load3(const double* p, std::size_t k) {
  return {p[3 * k], p[3 * k + 1], p[3 * k + 2]};
}
[[gnu::always_inline]] inline void store3(double* p, std::size_t k, V3 v) {
  p[3 * k] = v.x;
  p[3 * k + 1] = v.y;
  p[3 * k + 2] = v.z;
}

}  // namespace pelletdem::kernel
