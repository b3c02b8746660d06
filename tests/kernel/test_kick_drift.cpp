// SPDX-License-Identifier: MIT
// kick_drift (pelletdem/integrator.hpp) in its one pass does what the separate passes did: the
// half kick and drift, the orientation step, the load reset of the next evaluation (F = m·g or
// 0, T = 0), and the neighbour list's displacement test (NeighborList::needs_rebuild on the
// drifted positions), bit for bit, for a mover anywhere in the store, on 1, 2 and 3 threads.
#include <omp.h>

#include <catch2/catch.hpp>
#include <pelletdem/integrator.hpp>
#include <pelletdem/neighbor_list.hpp>
#include <pelletdem/orientation_kernel.hpp>
#include <pelletdem/random.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::same_bits;

namespace {

constexpr double kSkin = 0.1e-3;
constexpr double kDt = 1e-9;  // the drift itself moves a particle by about 1e-9 m

ParticleStore moving_cloud() {
  ParticleStore p = test::random_spheres(5000, 8, Vec3(0.01, 0.004, 0.02), 0.2e-3, 0.35e-3);
  Rng rng(21);
  const auto any = [&](double a) {
    return Vec3(rng.uniform(-a, a), rng.uniform(-a, a), rng.uniform(-a, a));
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = any(1.0);
    p.angular_velocity[i] = any(100.0);
    p.force[i] = any(1e-3);
    p.torque[i] = any(1e-9);
  }
  return p;
}

/// The separate passes: kick and drift per particle, then the orientation step over all.
void separate_passes(ParticleStore& p, const Vec3& gravity) {
  const double half = 0.5 * kDt;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] += (half * p.inv_mass[i]) * p.force[i];
    p.angular_velocity[i] += (half * p.inv_inertia[i]) * p.torque[i];
    p.position[i] += kDt * p.velocity[i];
    p.force[i] = gravity.squaredNorm() > 0.0 ? Vec3(p.mass[i] * gravity) : Vec3::Zero();
    p.torque[i].setZero();
  }
  if (p.tracks_orientation())
    rotate_range(p.orientation.data(), p.angular_velocity.data(), kDt, 0, p.size());
}

bool same_state(const ParticleStore& a, const ParticleStore& b) {
  return same_bits(a.position, b.position) && same_bits(a.velocity, b.velocity) &&
         same_bits(a.angular_velocity, b.angular_velocity) && same_bits(a.force, b.force) &&
         same_bits(a.torque, b.torque) && same_bits(a.orientation, b.orientation);
}

}  // namespace

TEST_CASE("kick_drift's one pass equals the separate passes and the neighbour list's test",
          "[neighbor][orientation]") {
  const ParticleStore base = moving_cloud();
  NeighborList list;
  list.set_skin(kSkin);
  list.rebuild(base, {});
  const DriftWatch watch{list.reference_positions().data(), list.rebuild_distance2()};
  for (const bool oriented : {false, true}) {
    for (const Vec3& gravity : {Vec3(Vec3::Zero()), Vec3(0.0, 0.0, -9.81)}) {
      for (const int threads : {1, 2, 3}) {
        omp_set_num_threads(threads);
        for (const std::size_t mover : {std::size_t{0}, std::size_t{1023}, std::size_t{1024},
                                        std::size_t{2500}, std::size_t{4999}}) {
          for (const double fraction : {0.49, 0.51}) {
            INFO("oriented " << oriented << ", gravity " << gravity.z() << ", threads " << threads
                             << ", mover " << mover << ", fraction " << fraction);
            ParticleStore p = base;
            if (oriented) p.track_orientation();
            p.position[mover].y() += fraction * kSkin;  // before the drift: past or short of s/2
            ParticleStore expect = p;
            separate_passes(expect, gravity);
            const bool expect_moved = list.needs_rebuild(expect);
            CHECK(expect_moved == (fraction > 0.5));
            ParticleStore unwatched = p;
            CHECK(kick_drift(p, kDt, gravity, watch) == expect_moved);
            CHECK(same_state(p, expect));
            CHECK_FALSE(kick_drift(unwatched, kDt, gravity));
            CHECK(same_state(unwatched, expect));
          }
        }
      }
    }
  }
  omp_set_num_threads(1);
}
