// SPDX-License-Identifier: MIT
// Properties every contact plugin must have, run over each contact model the registry knows
// (as test_bond_properties.cpp does for bond models): no load without overlap; a collision
// conserves linear momentum, and angular momentum too without rolling friction (the pair loads
// are action–reaction, torques included; a rolling resistance against each sphere's own spin,
// as the default CDT model, takes angular momentum out by design), and creates no energy; the loads
// are frame-objective (a rotated scene evolves as the rotated original); the stability bound is
// finite with contacts and infinite without.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

std::vector<std::string> contact_plugins() {
  return test::plugin_names(PluginKind::contact);
}

/// Two unequal spheres approaching obliquely with spin, about to touch; sliding friction on,
/// rolling friction μ_r, gravity off, rotated by `rotation`.
nlohmann::json oblique_pair(const std::string& model, const Eigen::Matrix3d& rotation,
                            double rolling_friction) {
  auto doc = test::minimal_scenario();
  doc["contact"] = {{"model", model}};
  doc["interactions"][0]["rolling_friction"] = rolling_friction;
  const Vec3 x0(0, 0, 0), x1(1.95e-3, 0.7e-3, 0.2e-3);
  const Vec3 v0(0.6, 0.05, 0), v1(-0.6, -0.1, 0.05);
  const Vec3 w0(300, -200, 500), w1(-400, 100, 250);
  doc["particles"]["inline"] = {sphere(rotation * x0, 1.0e-3, rotation * v0, rotation * w0),
                                sphere(rotation * x1, 0.9e-3, rotation * v1, rotation * w1)};
  doc["time_step"] = {{"mode", "fixed"}, {"value", 2e-8}};
  doc["stop"] = {{"max_steps", 1}};
  return doc;
}

}  // namespace

TEST_CASE("Every contact plugin: no load between separated spheres or a plate out of reach",
          "[contact][properties]") {
  for (const auto& model : contact_plugins()) {
    INFO("contact model " << model);
    auto doc = test::minimal_scenario();
    doc["contact"] = {{"model", model}};
    doc["particles"]["inline"] = {sphere(Vec3(0, 0, 0), 1e-3), sphere(Vec3(2.0001e-3, 0, 0), 1e-3)};
    auto sim = test::build(doc);
    for (int n = 0; n < 10; ++n) sim->step();
    CHECK(sim->pair_contacts().size() == 0);
    for (std::size_t i = 0; i < sim->particles.size(); ++i) {
      CHECK(sim->particles.force[i].norm() == 0.0);
      CHECK(sim->particles.torque[i].norm() == 0.0);
    }
    CHECK(sim->contact_timestep_limit() == std::numeric_limits<double>::infinity());
  }
}

TEST_CASE(
    "Every contact plugin: an oblique spinning collision conserves momentum, creates no "
    "energy and has a finite stability bound",
    "[contact][properties]") {
  const auto names = contact_plugins();
  REQUIRE(!names.empty());
  for (const auto& model : names) {
    for (const double mu_r : {0.0, 0.2}) {
      INFO("contact model " << model << ", rolling friction " << mu_r);
      auto sim = test::build(oblique_pair(model, Eigen::Matrix3d::Identity(), mu_r));
      const Vec3 p0 = sim->linear_momentum(), l0 = sim->angular_momentum();
      const double e0 = sim->kinetic_energy();
      double p_scale = 0.0, l_scale = 0.0;
      for (std::size_t i = 0; i < sim->particles.size(); ++i) {
        const auto& q = sim->particles;
        p_scale += q.mass[i] * q.velocity[i].norm();
        l_scale += q.mass[i] * q.position[i].norm() * q.velocity[i].norm() +
                   q.angular_velocity[i].norm() / q.inv_inertia[i];
      }
      std::size_t contact_steps = 0;
      double bound = std::numeric_limits<double>::infinity();
      for (int n = 0; n < 30000; ++n) {
        sim->step();
        if (sim->pair_contacts().size() > 0) {
          ++contact_steps;
          bound = std::min(bound, sim->contact_timestep_limit());
        }
        // Never more energy than at the start (the law may be elastic or dissipative).
        REQUIRE(sim->kinetic_energy() <= e0 * (1.0 + 1e-3));
      }
      REQUIRE(contact_steps > 20);                        // a real collision, resolved in steps
      CHECK(sim->pair_contacts().size() == 0);            // and over
      CHECK(sim->kinetic_energy() <= e0 * (1.0 + 1e-9));  // after it: no energy created
      CHECK((sim->linear_momentum() - p0).norm() / p_scale < 1e-12);
      if (mu_r == 0.0) CHECK((sim->angular_momentum() - l0).norm() / l_scale < 1e-10);
      CHECK(std::isfinite(bound));
      CHECK(bound > 2e-8);  // the fixed step of this test is inside the model's own bound
    }
  }
}

TEST_CASE(
    "Every contact plugin: loads are frame-objective (a rotated collision is the rotated "
    "original)",
    "[contact][properties]") {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Vec3(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  for (const auto& model : contact_plugins()) {
    INFO("contact model " << model);
    auto a = test::build(oblique_pair(model, Eigen::Matrix3d::Identity(), 0.2));
    auto b = test::build(oblique_pair(model, r, 0.2));
    double worst_v = 0.0, worst_w = 0.0, v_scale = 0.0, w_scale = 0.0;
    for (int n = 0; n < 8000; ++n) {
      a->step();
      b->step();
      for (std::size_t i = 0; i < 2; ++i) {
        worst_v =
            std::max(worst_v, (r * a->particles.velocity[i] - b->particles.velocity[i]).norm());
        worst_w = std::max(
            worst_w,
            (r * a->particles.angular_velocity[i] - b->particles.angular_velocity[i]).norm());
        v_scale = std::max(v_scale, a->particles.velocity[i].norm());
        w_scale = std::max(w_scale, a->particles.angular_velocity[i].norm());
      }
    }
    CHECK(worst_v / v_scale < 1e-9);
    CHECK(worst_w / w_scale < 1e-9);
  }
}
