// SPDX-License-Identifier: MIT
// The vectorised Hertz–Mindlin wall kernel equals the scalar law of contact_law.hpp bit for bit
// (R* = r_i, m* = m_i, the wall's velocity subtracted), on every instruction set and for any
// split of the contacts into ranges.
#include <catch2/catch.hpp>
#include <cmath>
#include <pelletdem/random.hpp>
#include <vector>

#include "contact_law.hpp"
#include "test_support.hpp"
#include "wall_kernel.hpp"

using namespace pelletdem;
using namespace pelletdem::hertz_mindlin;
using test::same_bits;

namespace {

/// Particles of two materials against three walls (materials 0, 1, 1); springs zero, along the
/// normal, sticking or sliding; some contacts pulling away fast (attractive before the clip);
/// the (1,1) pair frictionless.
struct WallCase {
  static constexpr std::size_t kParticles = 100, kContacts = 533;
  std::vector<Index> particle, wall, material, wall_material{0, 1, 1};
  std::vector<double> normal, overlap, wall_velocity, spring, velocity, angular_velocity, radius,
      mass;
  std::vector<double> e_star{3.0e8, 1.1e9, 0.9e9, 4.0e9}, g_star{1.2e8, 4.0e8, 3.5e8, 1.5e9},
      beta{-0.30, -0.45, -0.40, -0.05}, mu_s{0.5, 0.3, 0.35, 0.0}, mu_r{0.05, 0.01, 0.02, 0.0};
  std::vector<double> force, torque, f_n, cdt;

  WallCase() {
    Rng rng(777);
    const auto u = [&](double lo, double hi) { return rng.uniform(lo, hi); };
    for (std::size_t p = 0; p < kParticles; ++p) {
      radius.push_back(u(0.1e-3, 0.4e-3));
      mass.push_back(1200.0 * 4.0 / 3.0 * kPi * std::pow(radius.back(), 3));
      material.push_back(static_cast<Index>(p % 2));
      for (int a = 0; a < 3; ++a) {
        velocity.push_back(u(-0.5, 0.5));
        angular_velocity.push_back(u(-3e3, 3e3));
      }
    }
    for (std::size_t k = 0; k < kContacts; ++k) {
      particle.push_back(static_cast<Index>((k * 7) % kParticles));
      wall.push_back(static_cast<Index>(k % 3));
      const std::size_t kind = k % 5;
      double n[3] = {u(-1.0, 1.0), u(-1.0, 1.0), u(-1.0, 1.0)};
      if (kind == 1) n[0] = n[1] = 0.0;
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (double& c : n) normal.push_back(c / len);
      overlap.push_back(u(1e-8, 1e-5));
      for (int a = 0; a < 3; ++a) {
        const double nc = normal[3 * k + static_cast<std::size_t>(a)];
        wall_velocity.push_back(k % 4 == 0 ? 0.0 : u(-0.1, 0.1));
        spring.push_back(kind == 0   ? 0.0
                         : kind == 1 ? 2e-6 * nc
                         : kind == 2 ? u(-1e-8, 1e-8)
                                     : u(-1e-5, 1e-5));
      }
      if (k % 13 == 0) {  // pulling away from the wall fast: F_n < 0 before the clip
        for (std::size_t a = 0; a < 3; ++a) wall_velocity[3 * k + a] = 50.0 * normal[3 * k + a];
      }
    }
  }

  WallKernelArgs args(bool clip) {
    for (auto* v : {&force, &torque}) v->assign(3 * kContacts, 0.0);
    for (auto* v : {&f_n, &cdt}) v->assign(kContacts, 0.0);
    return WallKernelArgs{particle.data(),
                          wall.data(),
                          normal.data(),
                          overlap.data(),
                          wall_velocity.data(),
                          spring.data(),
                          velocity.data(),
                          angular_velocity.data(),
                          radius.data(),
                          mass.data(),
                          material.data(),
                          wall_material.data(),
                          2,
                          e_star.data(),
                          g_star.data(),
                          beta.data(),
                          mu_s.data(),
                          mu_r.data(),
                          1e-7,
                          clip,
                          force.data(),
                          torque.data(),
                          f_n.data(),
                          cdt.data()};
  }
};

void check_wall_kernel(bool clip) {
  const WallCase initial;
  // The scalar law, as the plugin's scalar wall loop applied it.
  WallCase expect = initial;
  expect.force.assign(3 * WallCase::kContacts, 0.0);
  expect.torque.assign(3 * WallCase::kContacts, 0.0);
  std::size_t sliding = 0, attractive = 0;
  for (std::size_t k = 0; k < WallCase::kContacts; ++k) {
    const Index i = initial.particle[k];
    const std::size_t c = initial.material[i] * 2 + initial.wall_material[initial.wall[k]];
    const PairConstants pc{initial.e_star[c], initial.g_star[c], initial.beta[c], initial.mu_s[c],
                           initial.mu_r[c]};
    const Vec3 n = test::vec3_at(initial.normal, k);
    const double delta = initial.overlap[k];
    const double lever = initial.radius[i] - 0.5 * delta;
    const Vec3 v_c = test::vec3_at(initial.velocity, i) +
                     test::vec3_at(initial.angular_velocity, i).cross(lever * n) -
                     test::vec3_at(initial.wall_velocity, k);
    Vec3 spring = test::vec3_at(initial.spring, k);
    const Loads loads = normal_and_tangential(
        Kinematics{n, delta, initial.radius[i], initial.mass[i], v_c}, pc, clip, 1e-7, spring);
    const Vec3 f_t = loads.force_on_first + loads.f_n * n;
    const Vec3 t = (lever * n).cross(f_t);
    for (std::size_t a = 0; a < 3; ++a) {
      expect.spring[3 * k + a] = spring[static_cast<Eigen::Index>(a)];
      expect.force[3 * k + a] = loads.force_on_first[static_cast<Eigen::Index>(a)];
      expect.torque[3 * k + a] = t[static_cast<Eigen::Index>(a)];
    }
    expect.f_n.push_back(loads.f_n);
    expect.cdt.push_back(cdt_magnitude(pc.mu_r, loads.f_n, lever));
    attractive += loads.f_n < 0.0;
    const double cap = pc.mu_s * std::max(loads.f_n, 0.0);
    const double s_t = 8.0 * pc.g_star * std::sqrt(initial.radius[i] * delta);
    sliding += cap > 0.0 && std::abs(s_t * spring.norm() - cap) <= 1e-9 * cap;
  }
  CHECK(sliding > 30);
  if (!clip) CHECK(attractive > 5);
  if (clip) CHECK(attractive == 0);
  for (const KernelIsa isa : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512}) {
    if (!kernel_isa_supported(isa)) {
      WARN("instruction set " << static_cast<int>(isa) << " not available on this CPU");
      continue;
    }
    INFO("instruction set " << static_cast<int>(isa) << ", clip " << clip);
    WallCase got = initial;
    const WallKernelArgs args = got.args(clip);
    for (const auto& [k0, k1] : {std::pair<std::size_t, std::size_t>{0, 3},
                                 {3, 4},
                                 {4, 260},
                                 {260, WallCase::kContacts}}) {
      evaluate_wall_range(isa, args, k0, k1);
    }
    CHECK(same_bits(got.spring, expect.spring));
    CHECK(same_bits(got.force, expect.force));
    CHECK(same_bits(got.torque, expect.torque));
    CHECK(same_bits(got.f_n, expect.f_n));
    CHECK(same_bits(got.cdt, expect.cdt));
  }
}

}  // namespace

TEST_CASE("The Hertz-Mindlin wall kernel equals the scalar law on every instruction set",
          "[contact][kernel]") {
  check_wall_kernel(false);
  check_wall_kernel(true);
}
