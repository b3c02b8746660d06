// SPDX-License-Identifier: MIT
// The particle screen (pelletdem/particle_screen.hpp) before the every-16-steps checks: on a
// healthy state it flags nothing, and it flags every fault the exact checks catch (a non-finite
// value, a live particle outside the domain, |v|·dt > r/2 by a hair), wherever the particle sits
// in the store and on any thread count; removed particles are left out.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <pelletdem/particle_screen.hpp>
#include <pelletdem/random.hpp>
#include <utility>
#include <vector>

#include "test_support.hpp"

using namespace pelletdem;

namespace {

const Vec3 kLo = Vec3::Constant(-0.01), kHi = Vec3::Constant(0.01);
constexpr double kDt = 1e-7;

/// check_health's own rule for one particle (the exact serial check).
bool exact_fault(const ParticleStore& p, std::size_t i) {
  const bool finite =
      p.position[i].allFinite() && p.velocity[i].allFinite() && p.angular_velocity[i].allFinite();
  const Vec3& x = p.position[i];
  const bool outside = (x.array() < kLo.array()).any() || (x.array() > kHi.array()).any();
  return !finite || outside || p.velocity[i].norm() * kDt > 0.5 * p.radius[i];
}

ParticleStore healthy_state() {
  ParticleStore p = test::random_spheres(5000, 11, Vec3::Constant(0.004), 2e-4, 4e-4);
  Rng rng(3);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    p.angular_velocity[i] = Vec3(rng.uniform(-1e3, 1e3), 0.0, rng.uniform(-1e3, 1e3));
  }
  return p;
}

ParticleScreen screen(const ParticleStore& p, const std::vector<std::uint8_t>& removed = {}) {
  return screen_particles(p, removed.data(), removed.size(), kLo, kHi, kDt);
}

}  // namespace

TEST_CASE("The particle screen flags what the exact checks catch, and nothing else",
          "[kernel][domain]") {
  const ParticleStore base = healthy_state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    const ParticleScreen clean = screen(base);
    CHECK_FALSE(clean.outside);
    CHECK_FALSE(clean.unhealthy);
    for (const std::size_t i :
         {std::size_t{0}, std::size_t{2047}, std::size_t{2500}, std::size_t{4999}}) {
      INFO("threads " << threads << ", particle " << i);
      const double r = base.radius[i];
      const Vec3 dir = base.velocity[i].normalized();
      // Each fault alone, and whether it also lies outside the domain.
      struct Fault {
        const char* name;
        bool outside;
        std::function<void(ParticleStore&)> inject;
      };
      const std::vector<Fault> faults = {
          {"NaN spin", false, [&](ParticleStore& p) { p.angular_velocity[i].z() = nan; }},
          {"infinite velocity", false, [&](ParticleStore& p) { p.velocity[i].y() = -inf; }},
          {"NaN position", false, [&](ParticleStore& p) { p.position[i].x() = nan; }},
          {"infinite position", true, [&](ParticleStore& p) { p.position[i].z() = inf; }},
          {"just too fast", false,
           [&](ParticleStore& p) { p.velocity[i] = (0.5 * r / kDt * (1.0 + 1e-12)) * dir; }},
          {"outside", true, [&](ParticleStore& p) { p.position[i].y() = 0.0100001; }}};
      for (const Fault& fault : faults) {
        INFO(fault.name);
        ParticleStore p = base;
        fault.inject(p);
        REQUIRE(exact_fault(p, i));
        const ParticleScreen s = screen(p);
        CHECK(s.unhealthy);
        CHECK(s.outside == fault.outside);
        // A removed particle is not screened; one past the removal flags is live.
        std::vector<std::uint8_t> removed(p.size(), 0);
        removed[i] = 1;
        CHECK_FALSE(screen(p, removed).unhealthy);
        removed.assign(i, 0);
        CHECK(screen(p, removed).unhealthy);
      }
      // Fast but within the rule by a thousandth: the exact check passes it, and so does the
      // screen (its slack is a millionth).
      ParticleStore p = base;
      p.velocity[i] = (0.5 * r / kDt * (1.0 - 1e-3)) * dir;
      REQUIRE_FALSE(exact_fault(p, i));
      CHECK_FALSE(screen(p).unhealthy);
      // Without a positive step the speed rule does not apply (check_health's dt > 0 guard),
      // however fast the particle: with dt < 0, dt² > 0 would flag it.
      p.velocity[i] *= 1e6;
      for (const double dt : {0.0, -kDt})
        CHECK_FALSE(screen_particles(p, nullptr, 0, kLo, kHi, dt).unhealthy);
    }
  }
  omp_set_num_threads(1);
}
