// SPDX-License-Identifier: MIT
// T3 (docs/theory.md §8): tangential spring stiffness S_t = 8 G* sqrt(R* δ_n) with history,
// then the Coulomb plateau μ_s F_n. A kinematic sphere slides slowly along a plate
// of the same material at a fixed overlap, so δ_n and the normal stay constant.
#include <catch2/catch.hpp>
#include <cmath>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

TEST_CASE("T3 tangential stiffness and Coulomb limit", "[hertz][T3]") {
  const double r = 1e-3, delta = 1e-6, speed = 2e-3, mu = 0.5, dt = 1e-8;
  auto doc = test::minimal_scenario();
  doc["materials"]["plate"] = doc["materials"]["grain"];  // like-material pair: G* = 1.7143 GPa
  doc["interactions"][1] = {{"materials", {"grain", "plate"}},
                            {"friction", mu},
                            {"rolling_friction", 0.0},
                            {"restitution", 1.0}};  // e = 1: no damping
  doc["particles"]["inline"] = {
      sphere(Vec3(0, 0, r - delta), r, Vec3(speed, 0, 0), Vec3::Zero(), true)};
  doc["geometry"] = {{{"name", "plate"},
                      {"model", "plane"},
                      {"material", "plate"},
                      {"params", {{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}}}};
  doc["time_step"] = {{"mode", "fixed"}, {"value", dt}};
  auto sim = test::build(doc);

  const double g_star = 1.0 / (2.0 * 2.0 * (2.0 - 0.25) * (1.0 + 0.25) / 15e9);
  CHECK(g_star == Approx(1.7143e9).epsilon(3e-5));
  const double e_star = 1.0 / (2.0 * (1.0 - 0.25 * 0.25) / 15e9);
  const double s_t = 8.0 * g_star * std::sqrt(r * delta);
  const double f_n = 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(delta, 1.5);
  const double cap = mu * f_n;

  bool reached_plateau = false;
  double worst_pre = 0.0, worst_plateau = 0.0;
  for (int n = 1; n <= 40000; ++n) {
    sim->step();
    const double f_t = -sim->particles.force[0].x();  // spring opposes the sliding
    const double elastic = s_t * speed * dt * n;
    if (elastic < cap * (1.0 - 1e-9)) {
      worst_pre = std::max(worst_pre, std::abs(f_t - elastic) / elastic);
    } else if (elastic > cap * (1.0 + 1e-9)) {
      reached_plateau = true;
      worst_plateau = std::max(worst_plateau, std::abs(f_t - cap) / cap);
    }
    REQUIRE(sim->particles.force[0].z() == Approx(f_n).epsilon(1e-12));
  }
  INFO("pre-slip max rel error " << worst_pre << ", plateau max rel error " << worst_plateau);
  CHECK(reached_plateau);
  CHECK(worst_pre < 1e-9);
  CHECK(worst_plateau < 1e-9);
}
