// SPDX-License-Identifier: MIT
// T3 (docs/theory.md §8): tangential spring stiffness S_t = 8 G* sqrt(R* δ_n) with history,
// then the Coulomb plateau μ_s F_n. A kinematic sphere slides slowly along a plate
// of the same material at a fixed overlap, so δ_n and the normal stay constant.
#include <catch2/catch.hpp>
#include <cmath>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

/// Kinematic spheres on a plate of their own material at z = 0 (normal +z), friction mu, no
/// damping (e = 1), a fixed step dt.
nlohmann::json spheres_on_plate(const nlohmann::json& spheres, double mu, double dt) {
  auto doc = test::minimal_scenario();
  doc["materials"]["plate"] = doc["materials"]["grain"];  // like-material pair: G* = 1.7143 GPa
  doc["interactions"][1] = {{"materials", {"grain", "plate"}},
                            {"friction", mu},
                            {"rolling_friction", 0.0},
                            {"restitution", 1.0}};  // e = 1: no damping
  doc["particles"]["inline"] = spheres;
  doc["geometry"] = {{{"name", "plate"},
                      {"model", "plane"},
                      {"material", "plate"},
                      {"params", {{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}}}};
  doc["time_step"] = {{"mode", "fixed"}, {"value", dt}};
  return doc;
}

}  // namespace

TEST_CASE("T3 tangential stiffness and Coulomb limit", "[hertz][T3]") {
  const double r = 1e-3, delta = 1e-6, speed = 2e-3, mu = 0.5, dt = 1e-8;
  auto sim = test::build(spheres_on_plate(
      nlohmann::json::array(
          {sphere(Vec3(0, 0, r - delta), r, Vec3(speed, 0, 0), Vec3::Zero(), true)}),
      mu, dt));

  const double g_star = 1.0 / (2.0 * 2.0 * (2.0 - 0.25) * (1.0 + 0.25) / 15e9);
  CHECK(g_star == Approx(1.7143e9).epsilon(3e-5));
  const double e_star = 1.0 / (2.0 * (1.0 - 0.25 * 0.25) / 15e9);
  const double s_t = 8.0 * g_star * std::sqrt(r * delta);
  const double f_n = 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(delta, 1.5);
  const double cap = mu * f_n;

  test::RampThenLimit tangential;
  for (int n = 1; n <= 40000; ++n) {
    sim->step();
    const double f_t = -sim->particles.force[0].x();  // spring opposes the sliding
    tangential.add(f_t, s_t * speed * dt * n, cap);
    REQUIRE(sim->particles.force[0].z() == Approx(f_n).epsilon(1e-12));
  }
  INFO("pre-slip max rel error " << tangential.worst_ramp << ", plateau max rel error "
                                 << tangential.worst_limit);
  CHECK(tangential.reached_limit);
  CHECK(tangential.worst_ramp < 1e-9);
  CHECK(tangential.worst_limit < 1e-9);
}

TEST_CASE("A plate keeps the tangential history of the spheres touching it, and only theirs",
          "[hertz][T3][history]") {
  // Three spheres slide along a plate at a fixed overlap, each at its own speed (so their
  // springs differ); the middle one is lifted off for one step after 100 steps. Its spring
  // restarts from zero (50 steps of sliding after the return), its neighbours' springs keep all
  // 151 steps (all far below the Coulomb limit).
  const double r = 1e-3, delta = 1e-6, speed = 2e-3, dt = 1e-8;
  nlohmann::json spheres = nlohmann::json::array();
  const double speeds[3] = {speed, 1.5 * speed, 2.0 * speed};
  for (int k = 0; k < 3; ++k) {
    spheres.push_back(
        sphere(Vec3(3.0 * r * k, 0, r - delta), r, Vec3(speeds[k], 0, 0), Vec3::Zero(), true));
  }
  auto sim = test::build(spheres_on_plate(spheres, 0.5, dt));
  const double g_star = 1.0 / (2.0 * 2.0 * (2.0 - 0.25) * (1.0 + 0.25) / 15e9);
  const double per_step = 8.0 * g_star * std::sqrt(r * delta) * speed * dt;  // S_t v Δt, N

  for (int n = 0; n < 100; ++n) sim->step();
  sim->particles.position[1].z() += 3.0 * delta;  // off the plate for one step
  sim->step();
  sim->particles.position[1].z() -= 3.0 * delta;
  for (int n = 0; n < 50; ++n) sim->step();
  const auto steps_of_history = [&](std::size_t i) {
    return -sim->particles.force[i].x() / (per_step * speeds[i] / speed);
  };
  CHECK(steps_of_history(0) == Approx(151.0).epsilon(1e-9));
  CHECK(steps_of_history(1) == Approx(50.0).epsilon(1e-9));
  CHECK(steps_of_history(2) == Approx(151.0).epsilon(1e-9));
}
