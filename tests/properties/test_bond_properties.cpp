// SPDX-License-Identifier: MIT
// Property tests written once and run over every registered bond plugin: zero load at
// rest, Newton's third law, rigid motion loads nothing, and consistent break records.
#include <catch2/catch.hpp>
#include <pelletdem/random.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;
using Chain = test::TouchingChain;

namespace {

std::vector<std::string> bond_plugins() {
  return test::plugin_names(PluginKind::bond);
}

/// Beam-equivalent elastic parameters, accepted by every built-in bond model.
nlohmann::json elastic(bool breakage) {
  return {
      {"youngs_modulus", Chain::youngs}, {"poisson_ratio", Chain::poisson}, {"breakage", breakage}};
}

nlohmann::json cluster(std::uint64_t seed, double speed, double spin) {
  Rng rng(seed);
  nlohmann::json spheres = nlohmann::json::array();
  for (int k = 0; k < 12; ++k) {
    const Vec3 p = 0.4e-3 * Vec3(k % 3, (k / 3) % 2, k / 6) +
                   2e-6 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    spheres.push_back(sphere(
        p, Chain::r, speed * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)),
        spin * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))));
  }
  return spheres;
}

}  // namespace

TEST_CASE("Every bond plugin: zero load at rest, Newton's third law, no load under rigid motion",
          "[bond][properties]") {
  const auto names = bond_plugins();
  REQUIRE(names.size() >= 2);
  for (const auto& model : names) {
    INFO("bond model " << model);
    const double ea = Chain::youngs * Chain::area();
    {  // at rest
      auto sim =
          test::build(test::bonded_scenario(cluster(1, 0.0, 0.0), 1.1, elastic(false), model));
      sim->keep_bond_loads(true);
      REQUIRE(sim->bonds.size() > 10);
      for (int n = 0; n < 200; ++n) sim->step();
      double worst = 0.0;
      for (std::size_t b = 0; b < sim->bonds.size(); ++b) {
        worst = std::max({worst, sim->bonds.force_on_first[b].norm(),
                          sim->bonds.torque_on_first[b].norm() / Chain::length});
      }
      CHECK(worst == 0.0);
    }
    {  // moving: equal and opposite forces, and total momentum conserved
      auto sim =
          test::build(test::bonded_scenario(cluster(2, 0.05, 50.0), 1.1, elastic(false), model));
      sim->keep_bond_loads(true);
      const Vec3 p0 = sim->linear_momentum();
      double worst = 0.0, scale = 0.0;
      for (int n = 0; n < 2000; ++n) {
        sim->step();
        // The particles' forces (bond loads only here) sum to zero: each bond's second end
        // gets the negative of the first's force.
        Vec3 total = Vec3::Zero();
        for (const Vec3& f : sim->particles.force) total += f;
        worst = std::max(worst, total.norm());
        for (std::size_t b = 0; b < sim->bonds.size(); ++b)
          scale = std::max(scale, sim->bonds.force_on_first[b].norm());
      }
      CHECK(scale > 0.0);
      CHECK(worst <= 1e-12 * scale);
      CHECK((sim->linear_momentum() - p0).norm() <= 1e-12 * Chain::mass() * 12 * 0.05);
    }
    {  // rigid rotation about an oblique axis
      auto sim =
          test::build(test::bonded_scenario(cluster(3, 0.0, 0.0), 1.1, elastic(false), model));
      sim->keep_bond_loads(true);
      for (auto& k : sim->particles.kinematic) k = 1;
      std::fill(sim->particles.inv_mass.begin(), sim->particles.inv_mass.end(), 0.0);
      std::fill(sim->particles.inv_inertia.begin(), sim->particles.inv_inertia.end(), 0.0);
      const Vec3 axis = Vec3(-1.0, 0.5, 2.0).normalized();
      const std::vector<Vec3> x0 = sim->particles.position;
      const double dtheta = 2.0 * kPi / 1000.0;
      double worst = 0.0;
      for (int n = 1; n <= 1000; ++n) {
        const Eigen::AngleAxisd rot(dtheta * n, axis);
        for (std::size_t i = 0; i < x0.size(); ++i) {
          sim->particles.velocity[i] = (rot * x0[i] - sim->particles.position[i]) / sim->dt;
          sim->particles.angular_velocity[i] = axis * (dtheta / sim->dt);
        }
        sim->step();
        for (std::size_t b = 0; b < sim->bonds.size(); ++b)
          worst = std::max(worst, sim->bonds.force_on_first[b].norm() / ea);
      }
      CHECK(worst < 1e-5);
    }
  }
}

TEST_CASE("Every bond plugin: break records agree with the limits and broken bonds stay broken",
          "[bond][properties]") {
  for (const auto& model : bond_plugins()) {
    INFO("bond model " << model);
    auto params = elastic(true);
    params["tensile_strength"] = 5e6;  // weak bonds: many breaks in a short run
    params["shear_strength"] = 2e6;
    auto sim = test::build(test::bonded_scenario(cluster(4, 3.0, 3000.0), 1.1, params, model));
    std::vector<std::uint8_t> was_broken(sim->bonds.size(), 0);
    for (int n = 0; n < 3000; ++n) {
      sim->step();
      for (std::size_t b = 0; b < sim->bonds.size(); ++b) {
        REQUIRE((!was_broken[b] || !sim->bonds.intact()[b]));  // never re-formed
        was_broken[b] = !sim->bonds.intact()[b];
      }
    }
    REQUIRE(sim->breaks.size() > 3);
    std::size_t broken = 0;
    for (auto w : was_broken) broken += w;
    CHECK(broken == sim->breaks.size());
    for (const auto& r : sim->breaks) {
      const auto& e = r.event;
      CHECK(e.modes != 0);
      CHECK(!sim->bonds.intact()[e.bond]);
      // Each declared mode is flagged exactly when its measure reached its limit.
      for (std::size_t m = 0; m < sim->failure_modes().size(); ++m) {
        INFO("mode " << sim->failure_modes()[m].name);
        if (e.modes & mode_flag(m))
          CHECK(e.measure[m] >= e.limit[m]);
        else
          CHECK(e.measure[m] < e.limit[m]);
      }
    }
  }
}
