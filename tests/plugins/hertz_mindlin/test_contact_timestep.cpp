// SPDX-License-Identifier: MIT
// T1c (docs/theory.md §1.3, §8): the contact stability bound and what the kernel does with it.
#include <catch2/catch.hpp>
#include <cmath>

#include "pelletdem/error.hpp"
#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

const double kR = 1e-3, kForce = 1.0, kDensity = 2500.0;
const double kEstar = 1.0 / ((1.0 - 0.25 * 0.25) / 15e9 + (1.0 - 0.3 * 0.3) / 7.6e9);
const double kGstar = 1.0 / (2.0 * 1.75 * 1.25 / 15e9 + 2.0 * 1.7 * 1.3 / 7.6e9);

double beta(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + kPi * kPi);
}

/// A sphere pressed on a plate by a body force F = 1 N (static overlap), sliding sideways.
nlohmann::json pressed_sphere(double restitution, double vx) {
  auto doc = test::minimal_scenario();
  doc["interactions"][1] = {{"materials", {"grain", "plate"}},
                            {"friction", 1.0},
                            {"rolling_friction", 0.0},
                            {"restitution", restitution}};
  doc["geometry"] = {{{"name", "plate"},
                      {"model", "plane"},
                      {"material", "plate"},
                      {"params", {{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}}}};
  const double mass = kDensity * 4.0 / 3.0 * kPi * kR * kR * kR;
  const double delta = std::pow(3.0 * kForce / (4.0 * kEstar * std::sqrt(kR)), 2.0 / 3.0);
  doc["particles"]["inline"] = {sphere(Vec3(0, 0, kR - delta), kR, Vec3(vx, 0, 0), Vec3::Zero())};
  doc["gravity"] = {0.0, 0.0, -kForce / mass};
  return doc;
}

/// The analytic bound at the static overlap: min of the damped normal and tangential limits.
double analytic_bound(double restitution) {
  const double mass = kDensity * 4.0 / 3.0 * kPi * kR * kR * kR;
  const double inertia = 0.4 * mass * kR * kR;
  const double delta = std::pow(3.0 * kForce / (4.0 * kEstar * std::sqrt(kR)), 2.0 / 3.0);
  const double lever = kR - 0.5 * delta;
  const double xi = -std::sqrt(5.0 / 6.0) * beta(restitution);
  const double s_n = 2.0 * kEstar * std::sqrt(kR * delta),
               s_t = 8.0 * kGstar * std::sqrt(kR * delta);
  const double inv_m_t = 1.0 / mass + lever * lever / inertia;  // 3.5/m (nearly)
  const double xi_t = xi * std::sqrt(inv_m_t * mass);
  const auto limit = [](double omega, double z) {
    return 2.0 / omega * (std::sqrt(1 + z * z) - z);
  };
  return std::min(limit(std::sqrt(s_n / mass), xi), limit(std::sqrt(s_t * inv_m_t), xi_t));
}

}  // namespace

TEST_CASE("T1c contact stability bound: damped normal and tangential modes, rotation included",
          "[hertz][timestep][T1c]") {
  for (double e : {0.5, 1e-4}) {
    auto doc = pressed_sphere(e, 0.0);
    doc["time_step"] = {{"mode", "fixed"}, {"value", 1e-9}};
    auto sim = test::build(doc);
    INFO("restitution " << e);
    CHECK(sim->contact_timestep_limit() == Approx(analytic_bound(e)).epsilon(1e-9));
  }
  // Near-critical damping (e = 1e-4) and the rotation the tangential force drives make the
  // tangential mode the binding one, at 0.17 of the undamped normal period bound.
  const double mass = kDensity * 4.0 / 3.0 * kPi * kR * kR * kR;
  const double delta = std::pow(3.0 * kForce / (4.0 * kEstar * std::sqrt(kR)), 2.0 / 3.0);
  const double undamped_normal = 2.0 * std::sqrt(mass / (2.0 * kEstar * std::sqrt(kR * delta)));
  CHECK(analytic_bound(1e-4) / undamped_normal == Approx(0.166).epsilon(0.01));
}

TEST_CASE("T1c an automatic step follows the contact bound; a fixed step above it stops the run",
          "[hertz][timestep][T1c]") {
  const double bound = analytic_bound(1e-4);
  SECTION("auto: dt = contact_fraction x bound once the contact is loaded") {
    auto doc = pressed_sphere(1e-4, 1e-3);
    doc["time_step"] = {{"mode", "auto"}, {"rayleigh_fraction", 1.0}, {"contact_fraction", 0.5}};
    auto sim = test::build(doc);
    for (int n = 0; n < 64; ++n) sim->step();
    CHECK(sim->dt == Approx(0.5 * bound).epsilon(1e-3));
    CHECK(sim->dt_initial() == Approx(0.5 * bound).epsilon(1e-3));
  }
  SECTION("fixed below the bound: the slip dies out and the sphere rolls at v0/(1 + I/(m l²))") {
    const double v0 = 1e-3;
    auto doc = pressed_sphere(1e-4, v0);
    doc["time_step"] = {{"mode", "fixed"}, {"value", 0.95 * bound}};
    auto sim = test::build(doc);
    for (int n = 0; n < 20000; ++n) sim->step();
    const auto& p = sim->particles;
    const double lever = kR - 0.5 * sim->geometry[0].max_overlap;
    const double slip = p.velocity[0].x() - p.angular_velocity[0].y() * lever;
    CHECK(std::abs(slip) < 1e-6 * v0);
    // Angular momentum about the contact point is conserved through the slip phase.
    CHECK(p.velocity[0].x() ==
          Approx(v0 / (1.0 + p.inertia[0] / (p.mass[0] * lever * lever))).epsilon(1e-4));
  }
  SECTION("fixed above the bound: the build names /time_step/value; in a run, a RunError") {
    auto doc = pressed_sphere(1e-4, 1e-3);
    doc["time_step"] = {{"mode", "fixed"}, {"value", 1.05 * bound}};
    try {
      test::build(doc);
      FAIL("no error");
    } catch (const InputError& e) {
      CHECK(e.pointer() == "/time_step/value");
      CHECK_THAT(std::string(e.what()), Catch::Contains("contact stability limit"));
    }
    // Dropped from above the plate: the contact forms, and stiffens, during the run.
    doc["particles"]["inline"][0]["position"] = {0.0, 0.0, 1.01 * kR};
    auto sim = test::build(doc);
    try {
      for (int n = 0; n < 200000; ++n) sim->step();
      FAIL("no error");
    } catch (const RunError& e) {
      CHECK(e.step() > 0);
      CHECK_THAT(std::string(e.what()), Catch::Contains("contact stability limit"));
    }
  }
}
