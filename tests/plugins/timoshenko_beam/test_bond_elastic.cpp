// SPDX-License-Identifier: MIT
// Timoshenko beam bond, static elastic cases of docs/theory.md §8: T4 (axial), T5 (cantilever),
// T6 (torsion), T12 (objectivity under rigid rotation about an oblique axis).
#include <catch2/catch.hpp>
#include <cmath>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;
using Chain = test::TouchingChain;

TEST_CASE("T4 axial stiffness, pulled then pushed, incremental and total form", "[bond][T4]") {
  const double v = 1e-3;
  for (bool total : {true, false}) {
    for (double direction : {1.0, -1.0}) {
      auto doc =
          test::bonded_scenario({sphere(Vec3::Zero(), Chain::r, Vec3::Zero(), Vec3::Zero(), true),
                                 sphere(Vec3(Chain::length, 0, 0), Chain::r,
                                        Vec3(direction * v, 0, 0), Vec3::Zero(), true)},
                                1.0001, {{"axial_total_form", total}});
      auto sim = test::build(doc);
      REQUIRE(sim->bonds.size() == 1);
      CHECK(Chain::axial_stiffness() == Approx(1.7279e5).epsilon(5e-5));
      double worst = 0.0;
      for (int n = 1; n <= 20000; ++n) {
        sim->step();
        const double stretch =
            sim->particles.position[1].x() - sim->particles.position[0].x() - Chain::length;
        if (std::abs(stretch) < 1e-7) continue;
        const double expected = -Chain::axial_stiffness() * stretch;  // load on β pulls it back
        worst =
            std::max(worst, std::abs(sim->particles.force[1].x() - expected) / std::abs(expected));
        REQUIRE(sim->particles.force[0].x() == Approx(-sim->particles.force[1].x()).epsilon(1e-12));
      }
      INFO("total form " << total << ", direction " << direction << ": max rel error " << worst);
      CHECK(worst < 1e-6);
    }
  }
}

namespace {

/// Straight touching chain of `count` spheres along x; sphere 0 clamped; load on the last.
nlohmann::json cantilever(int count, const Vec3& tip_force, const Vec3& tip_torque) {
  nlohmann::json spheres = nlohmann::json::array();
  for (int k = 0; k < count; ++k) {
    auto s = sphere(Vec3(k * Chain::length, 0, 0), Chain::r, Vec3::Zero(), Vec3::Zero(), k == 0);
    if (k == count - 1) {
      s["applied_force"] = {tip_force.x(), tip_force.y(), tip_force.z()};
      s["applied_torque"] = {tip_torque.x(), tip_torque.y(), tip_torque.z()};
    }
    spheres.push_back(s);
  }
  auto doc = test::bonded_scenario(spheres);
  doc["damping"] = {{"local_nonviscous", 0.7}};  // relaxation to the static state
  return doc;
}

/// Steps until the kinetic energy has stayed tiny; returns the tip's accumulated rotation.
Vec3 relax(Simulation& sim, Index tip, int max_steps) {
  Vec3 rotation = Vec3::Zero();
  for (int n = 0; n < max_steps; ++n) {
    sim.step();
    rotation += sim.dt * sim.particles.angular_velocity[tip];
  }
  return rotation;
}

}  // namespace

TEST_CASE("T5 Timoshenko cantilever: tip deflection and rotation", "[bond][T5]") {
  const double p = 1e-4;
  auto sim = test::build(cantilever(11, Vec3(0, p, 0), Vec3::Zero()));
  REQUIRE(sim->bonds.size() == 10);
  const Vec3 rotation = relax(*sim, 10, 120000);
  const double lt = 10 * Chain::length;
  const double bending = p * lt * lt * lt / (3.0 * Chain::youngs * Chain::inertia());
  const double shear = p * lt * (10.0 / 9.0) / (Chain::shear_modulus() * Chain::area());
  CHECK(bending == Approx(3.0866e-6).epsilon(5e-5));
  CHECK(bending + shear == Approx(3.1034e-6).epsilon(5e-5));
  const double deflection = sim->particles.position[10].y();
  const double tip_rotation = p * lt * lt / (2.0 * Chain::youngs * Chain::inertia());
  INFO("tip deflection " << deflection << " m (theory " << bending + shear << "), rotation "
                         << rotation.z() << " rad (theory " << tip_rotation << "), KE "
                         << sim->kinetic_energy());
  CHECK(deflection == Approx(bending + shear).epsilon(1e-3));
  CHECK(rotation.z() == Approx(tip_rotation).epsilon(1e-3));
  CHECK(tip_rotation == Approx(1.1575e-3).epsilon(5e-5));
}

TEST_CASE("T6 torsion of a clamped chain", "[bond][T6]") {
  const double torque = 1e-6;
  auto sim = test::build(cantilever(11, Vec3::Zero(), Vec3(torque, 0, 0)));
  const Vec3 rotation = relax(*sim, 10, 60000);
  const double expected = torque * 10 * Chain::length / (Chain::shear_modulus() * Chain::polar());
  INFO("twist " << rotation.x() << " rad, theory " << expected);
  CHECK(expected == Approx(7.5237e-3).epsilon(5e-5));
  CHECK(rotation.x() == Approx(expected).epsilon(1e-3));
}

TEST_CASE("T12 objectivity: a rigid rotation about an oblique axis loads nothing", "[bond][T12]") {
  // L-shaped cluster: 0-1 along x, 1-2 along y.
  // Stiffness-proportional damping must not load a rigid motion either (K annihilates it).
  const std::string damping = GENERATE(as<std::string>{}, "none", "stiffness_proportional");
  const Vec3 x0(0, 0, 0), x1(Chain::length, 0, 0), x2(Chain::length, Chain::length, 0);
  auto doc = test::bonded_scenario({sphere(x0, Chain::r, Vec3::Zero(), Vec3::Zero(), true),
                                    sphere(x1, Chain::r, Vec3::Zero(), Vec3::Zero(), true),
                                    sphere(x2, Chain::r, Vec3::Zero(), Vec3::Zero(), true)},
                                   1.0001, {{"damping", {{"type", damping}, {"ratio", 0.2}}}});
  auto sim = test::build(doc);
  sim->keep_bond_loads(true);
  REQUIRE(sim->bonds.size() == 2);
  const Vec3 axis = Vec3(1.0, 2.0, 3.0).normalized();
  const Vec3 translation_velocity(0.01, -0.02, 0.005);
  const double dtheta = 2.0 * kPi / 1000.0;
  const Vec3 omega = axis * (dtheta / sim->dt);
  const Vec3 centre = (x0 + x1 + x2) / 3.0;
  const std::vector<Vec3> initial = sim->particles.position;
  double worst_force = 0.0, worst_moment = 0.0, worst_strain = 0.0;
  const double ea = Chain::youngs * Chain::area();
  for (int n = 1; n <= 1000; ++n) {
    // Prescribe the exact rigid displacement over the step through the kinematic velocities.
    const Eigen::AngleAxisd rot(dtheta * n, axis);
    const Vec3 c_now = centre + translation_velocity * (n * sim->dt);
    for (Index i = 0; i < 3; ++i) {
      const Vec3 target = c_now + rot * (initial[i] - centre);
      sim->particles.velocity[i] = (target - sim->particles.position[i]) / sim->dt;
      sim->particles.angular_velocity[i] = omega;
    }
    sim->step();
    for (std::size_t b = 0; b < sim->bonds.size(); ++b) {
      worst_force = std::max(worst_force, sim->bonds.force_on_first[b].norm() / ea);
      worst_moment =
          std::max({worst_moment, sim->bonds.torque_on_first[b].norm() / (ea * Chain::length),
                    sim->bonds.torque_on_second[b].norm() / (ea * Chain::length)});
    }
    const double l01 = (sim->particles.position[1] - sim->particles.position[0]).norm();
    worst_strain = std::max(worst_strain, std::abs(l01 - Chain::length) / Chain::length);
  }
  INFO("damping " << damping << ": max |F|/(E_b A) " << worst_force << ", max |M|/(E_b A L) "
                  << worst_moment << ", strain " << worst_strain);
  CHECK(worst_strain < 1e-12);
  CHECK(worst_force < 1e-5);
  CHECK(worst_moment < 1e-5);
}

TEST_CASE("A bond model with no bond formed steps without touching its empty arrays",
          "[bond][timoshenko]") {
  // Found by the scenario fuzzer under UBSan: the beam took pointers into empty bond arrays
  // (a member call on a null pointer). Two spheres far apart: no bond forms.
  auto sim = test::build(test::bonded_scenario(
      {sphere(Vec3::Zero(), Chain::r), sphere(Vec3(10.0 * Chain::r, 0, 0), Chain::r)}));
  REQUIRE(sim->bonds_initial() == 0);
  for (int k = 0; k < 3; ++k) sim->step();
  CHECK(sim->bonds.size() == 0);
  CHECK(sim->particles.force[0].norm() == 0.0);
}
