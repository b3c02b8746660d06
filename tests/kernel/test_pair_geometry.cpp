// SPDX-License-Identifier: MIT
// The vectorised pair geometry (pelletdem/pair_geometry.hpp) equals the scalar Eigen form the
// gather used before, d = sqrt(Δx.squaredNorm()), n = Δx / d, δ_n = r_i + r_j − d, bit for bit,
// on every instruction set and for any split of the batch into ranges.
#include <catch2/catch.hpp>
#include <cmath>
#include <pelletdem/pair_geometry.hpp>
#include <pelletdem/random.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::same_bits;

namespace {

struct PairGeometry {
  std::vector<Vec3> normal;
  std::vector<double> distance, overlap;
  explicit PairGeometry(std::size_t n)
      : normal(n, Vec3::Constant(-1.0)), distance(n, -1.0), overlap(n, -1.0) {}
};

}  // namespace

TEST_CASE("The pair geometry kernel equals the scalar form on every instruction set",
          "[kernel][contact]") {
  const ParticleStore p = test::random_spheres(400, 17, Vec3::Constant(0.004), 2e-4, 4e-4);
  std::vector<Index> first, second;
  Rng rng(5);
  for (std::size_t k = 0; k < 1501; ++k) {
    const auto i = static_cast<Index>(rng.uniform(0.0, 399.0));
    const auto j = static_cast<Index>(rng.uniform(static_cast<double>(i) + 1.0, 400.0));
    first.push_back(i);
    second.push_back(std::min<Index>(j, 399));
  }
  const std::size_t n = first.size();
  PairGeometry expect(n);
  std::size_t touching = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Index i = first[k], j = second[k];
    const Vec3 dx = p.position[j] - p.position[i];
    const double d = std::sqrt(dx.squaredNorm());
    expect.normal[k] = dx / d;
    expect.distance[k] = d;
    expect.overlap[k] = p.radius[i] + p.radius[j] - d;
    touching += expect.overlap[k] > 0.0;
  }
  CHECK(touching > 10);
  const auto run = [&](KernelIsa isa,
                       const std::vector<std::pair<std::size_t, std::size_t>>& ranges) {
    PairGeometry out(n);
    const PairGeometryArgs args{first.data(),
                                second.data(),
                                p.position.data()->data(),
                                p.radius.data(),
                                out.normal.data()->data(),
                                out.distance.data(),
                                out.overlap.data()};
    for (const auto& [k0, k1] : ranges) pair_geometry_range(isa, args, k0, k1);
    return out;
  };
  for (const KernelIsa isa : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512}) {
    if (!kernel_isa_supported(isa)) {
      WARN("instruction set " << static_cast<int>(isa) << " not available on this CPU");
      continue;
    }
    INFO("instruction set " << static_cast<int>(isa));
    const PairGeometry got = run(isa, {{0, 7}, {7, 8}, {8, 900}, {900, n}});
    CHECK(same_bits(got.normal, expect.normal));
    CHECK(same_bits(got.distance, expect.distance));
    CHECK(same_bits(got.overlap, expect.overlap));
  }
}
