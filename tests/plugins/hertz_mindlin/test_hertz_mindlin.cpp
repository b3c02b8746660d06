// SPDX-License-Identifier: MIT
// T1, T1b (docs/theory.md §8): Hertz normal force and stiffness, sphere–sphere and sphere–plate.
#include <catch2/catch.hpp>
#include <cmath>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

double hertz(double e_star, double r_star, double delta) {
  return 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(delta, 1.5);
}

/// Two kinematic spheres (R = 1 mm) at rest at overlap δ: the initial loads are pure Hertz.
std::unique_ptr<Simulation> pair_at_overlap(double delta, double friction = 0.5) {
  auto doc = test::minimal_scenario();
  doc["interactions"][0]["friction"] = friction;
  doc["particles"]["inline"] = {
      sphere(Vec3::Zero(), 1e-3, Vec3::Zero(), Vec3::Zero(), true),
      sphere(Vec3(2e-3 - delta, 0, 0), 1e-3, Vec3::Zero(), Vec3::Zero(), true)};
  return test::build(doc);
}

std::unique_ptr<Simulation> sphere_on_plate_at_overlap(double delta) {
  auto doc = test::minimal_scenario();
  doc["particles"]["inline"] = {
      sphere(Vec3(0, 0, 1e-3 - delta), 1e-3, Vec3::Zero(), Vec3::Zero(), true)};
  doc["geometry"] = {{{"name", "plate"},
                      {"model", "plane"},
                      {"material", "plate"},
                      {"params", {{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}}}};
  return test::build(doc);
}

}  // namespace

TEST_CASE("T1 Hertz normal force between two spheres", "[hertz][T1]") {
  const double e_star = 1.0 / (2.0 * (1.0 - 0.25 * 0.25) / 15e9);
  REQUIRE(e_star == Approx(8.0e9).epsilon(1e-12));
  const double r_star = 0.5e-3;
  struct Case {
    double delta, published;
  };
  for (const Case c : {Case{1e-6, 0.23851}, Case{10e-6, 7.5425}}) {
    auto sim = pair_at_overlap(c.delta);
    const double expected = hertz(e_star, r_star, c.delta);
    const Vec3 f_on_second = sim->particles.force[1];
    CHECK(f_on_second.x() == Approx(expected).epsilon(1e-12));
    CHECK(std::abs(f_on_second.y()) + std::abs(f_on_second.z()) == 0.0);
    CHECK((sim->particles.force[0] + f_on_second).norm() == 0.0);  // Newton's third law
    CHECK(expected == Approx(c.published).epsilon(5e-5));  // docs/theory.md §8's printed digits
  }
  // Tangent stiffness S_n = 2E*sqrt(R*δ) via the frictionless contact's step bound
  // (2/ω)(sqrt(1+ξ²) − ξ), ω² = S_n/m*, ξ = sqrt(5/6)|β| (e = 0.5).
  auto sim = pair_at_overlap(1e-6, 0.0);
  const double m_star = 0.5 * sim->particles.mass[0];
  const double l = std::log(0.5), xi = std::sqrt(5.0 / 6.0) * -l / std::sqrt(l * l + kPi * kPi);
  const double omega = 2.0 * (std::sqrt(1.0 + xi * xi) - xi) / sim->contact_timestep_limit();
  const double s_n = m_star * omega * omega;
  CHECK(s_n == Approx(3.5777e5).epsilon(5e-5));
  CHECK(s_n == Approx(2.0 * e_star * std::sqrt(r_star * 1e-6)).epsilon(1e-12));
}

TEST_CASE("T1b Hertz normal force between a sphere and a plate", "[hertz][T1b]") {
  const double e_star = 1.0 / ((1.0 - 0.25 * 0.25) / 15e9 + (1.0 - 0.3 * 0.3) / 7.6e9);
  CHECK(e_star == Approx(5.4874e9).epsilon(2e-5));
  for (double delta : {1e-6, 10e-6}) {
    auto sim = sphere_on_plate_at_overlap(delta);
    const double expected = hertz(e_star, 1e-3, delta);
    CHECK(sim->particles.force[0].z() == Approx(expected).epsilon(1e-12));
    CHECK(sim->geometry[0].reaction_force.z() == Approx(-expected).epsilon(1e-12));
    CHECK(sim->geometry[0].max_overlap == Approx(delta).epsilon(1e-9));
    CHECK(sim->geometry[0].contacts == 1);
  }
}

TEST_CASE("Separated spheres feel no force", "[hertz]") {
  auto doc = test::minimal_scenario();
  auto sim = test::build(doc);  // centres 3 mm apart, radii 1 mm
  CHECK(sim->particles.force[0].norm() == 0.0);
  CHECK(sim->pair_contacts().size() == 0);
}
