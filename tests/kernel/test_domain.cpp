// SPDX-License-Identifier: MIT
// The domain: a particle leaving it stops the run (unstable), or, with on_exit "remove",
// an unbonded particle is frozen where it left and counted.
#include <catch2/catch.hpp>
#include <limits>
#include <optional>
#include <pelletdem/error.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

/// The RunError that `steps` steps of `sim` throw; none if they all pass.
std::optional<RunError> run_error_within(Simulation& sim, int steps) {
  try {
    for (int n = 0; n < steps; ++n) sim.step();
  } catch (const RunError& e) {
    return e;
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("A particle leaving the domain: error by default, removal on request", "[domain]") {
  auto doc = test::minimal_scenario();
  doc["particles"]["inline"][1]["velocity"] = {20.0, 0.0, 0.0};
  doc["domain"] = {{"min", {-0.01, -0.01, -0.01}}, {"max", {0.01, 0.01, 0.01}}};
  doc["stop"] = {{"max_steps", 40000}};
  SECTION("error") {
    auto sim = test::build(doc);
    const auto error = run_error_within(*sim, 40000);
    REQUIRE(error);
    CHECK_THAT(error->cause(), Catch::Contains("left the domain"));
    CHECK(sim->particles.position[1].x() > 0.01);
    CHECK(sim->particles.position[1].x() <
          0.01 + 16 * 20.0 * sim->dt);  // found within one check interval
  }
  SECTION("remove") {
    doc["domain"]["on_exit"] = "remove";
    auto sim = test::build(doc);
    for (int n = 0; n < 40000; ++n) sim->step();
    CHECK(sim->particles_removed() == 1);
    CHECK(sim->particles.velocity[1].norm() == 0.0);
    CHECK(sim->particles.position[1].x() > 0.01);
  }
}

TEST_CASE("Removed debris meets nothing again, not even an infinite plane sweeping past it",
          "[domain]") {
  // One sphere leaves the domain at +x; a plane following 0.5 mm behind it at the same speed
  // reaches the frozen sphere after its removal and must sweep through without touching it.
  auto doc = test::minimal_scenario();
  doc["particles"]["inline"] = {
      sphere(Vec3(3e-3, 0, 0), 1e-3, Vec3(20.0, 0, 0), Vec3::Zero(), false)};
  doc["geometry"] = {
      {{"name", "sweeper"},
       {"model", "plane"},
       {"material", "plate"},
       {"params", {{"point", {1.5e-3, 0, 0}}, {"normal", {1, 0, 0}}, {"velocity", {20, 0, 0}}}}}};
  doc["domain"] = {
      {"min", {-0.01, -0.01, -0.01}}, {"max", {0.01, 0.01, 0.01}}, {"on_exit", "remove"}};
  auto sim = test::build(doc);
  bool removed = false, swept_past = false;
  for (int n = 0; n < 200000 && !swept_past; ++n) {
    sim->step();
    removed = removed || sim->particles_removed() == 1;
    if (removed) {
      REQUIRE(sim->wall_contacts().size() == 0);
      REQUIRE(sim->geometry[0].max_overlap == 0.0);
      REQUIRE(sim->geometry[0].reaction_force.norm() == 0.0);
    } else {
      REQUIRE(sim->wall_contacts().size() == 0);  // the plane trails the moving sphere
    }
    swept_past = sim->geometry[0].anchor().x() > sim->particles.position[0].x() + 1e-3;
  }
  CHECK(removed);
  CHECK(swept_past);
}

TEST_CASE("Bonds go with removed debris: counted as removed, not broken", "[domain][bond]") {
  // Two bonded kinematic spheres leave the domain together; the bond goes when the first
  // of them is removed and is not counted again for the second.
  using Chain = test::TouchingChain;
  const Vec3 v(20.0, 0, 0);
  auto doc = test::bonded_scenario(
      {sphere(Vec3(8e-3, 0, 0), Chain::r, v, Vec3::Zero(), true),
       sphere(Vec3(8e-3 + Chain::length, 0, 0), Chain::r, v, Vec3::Zero(), true)},
      1.0001);
  doc["domain"] = {
      {"min", {-0.01, -0.01, -0.01}}, {"max", {0.01, 0.01, 0.01}}, {"on_exit", "remove"}};
  auto sim = test::build(doc);
  REQUIRE(sim->bonds.size() == 1);
  for (int n = 0; n < 200000 && sim->particles_removed() < 2; ++n) sim->step();
  CHECK(sim->particles_removed() == 2);
  CHECK(sim->bonds_removed() == 1);
  CHECK(sim->bonds_intact() == 0);
  CHECK(sim->bonds.intact()[0] == 0);
  CHECK(sim->breaks.empty());
}

TEST_CASE("A non-finite or too fast particle stops the run within one check interval", "[domain]") {
  // The checks run every 16 steps behind the particle screen (pelletdem/particle_screen.hpp);
  // each fault must still reach its error, at the first check.
  auto sim = test::build(test::minimal_scenario());
  SECTION("non-finite") {
    sim->particles.angular_velocity[1].y() = std::numeric_limits<double>::quiet_NaN();
    const auto error = run_error_within(*sim, 16);
    REQUIRE(error);
    CHECK_THAT(error->cause(), Catch::Contains("non-finite"));
    CHECK(error->step() == 16);
  }
  SECTION("too fast") {
    // Away from the other sphere, 0.6 radius a step.
    sim->particles.velocity[1] = Vec3(0.6 * 1e-3 / sim->dt, 0.0, 0.0);
    const auto error = run_error_within(*sim, 16);
    REQUIRE(error);
    CHECK_THAT(error->cause(), Catch::Contains("more than half its radius"));
    CHECK(error->step() == 16);
  }
}
