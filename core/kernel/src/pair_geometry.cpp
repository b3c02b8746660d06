// SPDX-License-Identifier: MIT
//
// Contact normal, centre distance and overlap of sphere pairs (pelletdem/pair_geometry.hpp;
// docs/theory.md §2): the three divisions and the square root of each contact, which the
// scalar gather spent most of its time on, run here over whole vectors. Built with
// -ffp-contract=off and -fno-math-errno (core/CMakeLists.txt), like the plugins' kernels.
#include "pelletdem/pair_geometry.hpp"

#include <cmath>

#include "pelletdem/kernel_v3.hpp"

namespace pelletdem {
namespace {

using namespace pelletdem::kernel;

[[gnu::always_inline]] inline void pair_geometry_body(const PairGeometryArgs& a, std::size_t begin,
                                                      std::size_t end) {
  const Index* const __restrict first = a.first;
  const Index* const __restrict second = a.second;
  const double* const __restrict x = a.position;
  const double* const __restrict r = a.radius;
  double* const __restrict nrm = a.normal;
  double* const __restrict dst = a.distance;
  double* const __restrict ovl = a.overlap;
#pragma GCC ivdep
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = first[k], j = second[k];
    const V3 dx = load3(x, j) - load3(x, i);
    const double d = std::sqrt(dot(dx, dx));  // Eigen's squaredNorm order
    store3(nrm, k, V3{dx.x / d, dx.y / d, dx.z / d});
    dst[k] = d;
    ovl[k] = r[i] + r[j] - d;
  }
}

}  // namespace

void pair_geometry_range(KernelIsa isa, const PairGeometryArgs& a, std::size_t begin,
                         std::size_t end) {
  KernelVariants<PairGeometryArgs, pair_geometry_body>::run(isa, a, begin, end);
}

void pair_geometry_range(const PairGeometryArgs& a, std::size_t begin, std::size_t end) {
  static const KernelIsa isa = best_kernel_isa();
  pair_geometry_range(isa, a, begin, end);
}

}  // namespace pelletdem
