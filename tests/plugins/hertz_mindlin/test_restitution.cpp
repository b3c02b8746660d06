// SPDX-License-Identifier: MIT
// T2, T2b (docs/theory.md §8): measured coefficient of restitution of the damped Hertz law,
// head-on between two spheres and against a fixed plate, with and without clipping
// of the attractive normal force.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

struct Expectation {
  double input, unclipped, clipped;
};
// Clipped values of docs/theory.md §8 (verified by integrating the contact ODE).
const Expectation kCases[] = {
    {0.9, 0.9, 0.902}, {0.5, 0.5, 0.550}, {0.1, 0.1, 0.253}, {1e-4, 1e-4, 0.146}};

void set_restitution(nlohmann::json& doc, double e, bool clip) {
  for (auto& it : doc["interactions"]) {
    it["restitution"] = e;
    it["friction"] = 0.0;
    it["rolling_friction"] = 0.0;
  }
  doc["contact"]["params"] = {{"clip_attractive_normal", clip}};
}

/// Runs until the bodies have separated and returns v'_rel / v_rel.
/// Damping acts on the half-step velocity (docs/theory.md §1.2), a first-order error in dt that
/// matters only where the rebound is a tiny residual (e = 1e-4 against a 2e-6 tolerance),
/// so that case runs with a twenty times finer step.
double measured_restitution(nlohmann::json doc, double v_rel, bool wall, double steps_per_contact) {
  // Contact time t_c = 2.868 (m*²/(R* E*² v))^{1/5}.
  const double m = 2500.0 * 4.0 / 3.0 * kPi * 1e-9;
  const double m_star = wall ? m : 0.5 * m;
  const double r_star = wall ? 1e-3 : 0.5e-3;
  const double e_star = wall ? 5.4874e9 : 8e9;
  const double t_c = 2.868 * std::pow(m_star * m_star / (r_star * e_star * e_star * v_rel), 0.2);
  doc["time_step"] = {{"mode", "fixed"}, {"value", t_c / steps_per_contact}};
  auto sim = test::build(doc);
  for (int n = 0; n < 2000000; ++n) {
    sim->step();
    const bool apart = wall ? sim->wall_contacts().size() == 0 : sim->pair_contacts().size() == 0;
    if (apart && sim->time() > 0.5 * t_c) {
      const double v_after = wall ? sim->particles.velocity[0].z()
                                  : sim->particles.velocity[1].x() - sim->particles.velocity[0].x();
      return v_after / v_rel;
    }
  }
  FAIL("bodies never separated");
  return 0.0;
}

/// Runs every restitution case (both clip settings) on the set-up `make_doc` builds and checks
/// the tolerances of docs/theory.md §8: 1 %, or 2e-6 absolute for the unclipped e = 1e-4.
void check_all_restitutions(const std::function<nlohmann::json()>& make_doc, bool wall) {
  for (const auto& c : kCases) {
    for (bool clip : {false, true}) {
      auto doc = make_doc();
      set_restitution(doc, c.input, clip);
      const double e = measured_restitution(doc, 1.0, wall, c.input < 1e-3 ? 8000.0 : 400.0);
      const double expected = clip ? c.clipped : c.unclipped;
      INFO("input e = " << c.input << ", clip = " << clip << ", measured " << e);
      if (!clip && c.input < 1e-3) {
        CHECK(std::abs(e - expected) < 2e-6);
      } else {
        CHECK(e == Approx(expected).epsilon(0.01));
      }
    }
  }
}

}  // namespace

TEST_CASE("T2 restitution, head-on sphere pair", "[hertz][T2]") {
  check_all_restitutions(
      [] {
        auto doc = test::minimal_scenario();
        // Touching at t = 0, approaching at 1 m/s relative.
        doc["particles"]["inline"] = {sphere(Vec3::Zero(), 1e-3, Vec3(0.5, 0, 0)),
                                      sphere(Vec3(2e-3, 0, 0), 1e-3, Vec3(-0.5, 0, 0))};
        return doc;
      },
      false);
}

TEST_CASE("T2b restitution, sphere against a fixed plate", "[hertz][T2b]") {
  check_all_restitutions(
      [] {
        auto doc = test::minimal_scenario();
        doc["particles"]["inline"] = {sphere(Vec3(0, 0, 1e-3), 1e-3, Vec3(0, 0, -1.0))};
        doc["geometry"] = {{{"name", "plate"},
                            {"model", "plane"},
                            {"material", "plate"},
                            {"params", {{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}}}};
        return doc;
      },
      true);
}
