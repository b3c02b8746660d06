// SPDX-License-Identifier: MIT
// T19 (docs/theory.md §8): total linear momentum is conserved by particle–particle contacts
// (normal, damping, friction; rolling torques do not touch it).
#include <catch2/catch.hpp>
#include <pelletdem/random.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

TEST_CASE("T19 linear momentum is conserved in a colliding cloud", "[momentum][T19]") {
  auto doc = test::minimal_scenario();
  doc["interactions"][0]["rolling_friction"] = 0.3;
  doc["particles"]["inline"] = nlohmann::json::array();
  Rng rng(42);
  for (int z = 0; z < 3; ++z) {
    for (int y = 0; y < 3; ++y) {
      for (int x = 0; x < 3; ++x) {
        const Vec3 pos = 2.05e-3 * Vec3(x, y, z);
        const Vec3 vel =
            Vec3(1.0, 0.2, 0.0) + Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        const Vec3 spin(rng.uniform(-500, 500), rng.uniform(-500, 500), rng.uniform(-500, 500));
        doc["particles"]["inline"].push_back(sphere(pos, rng.uniform(0.8e-3, 1e-3), vel, spin));
      }
    }
  }
  doc["time_step"] = {{"mode", "fixed"}, {"value", 1e-7}};
  auto sim = test::build(doc);
  const Vec3 p0 = sim->linear_momentum();
  double scale = 0.0;
  for (std::size_t i = 0; i < sim->particles.size(); ++i)
    scale += sim->particles.mass[i] * sim->particles.velocity[i].norm();
  std::size_t contact_steps = 0;
  for (int n = 0; n < 40000; ++n) {
    sim->step();
    contact_steps += sim->pair_contacts().size();
  }
  INFO("contact evaluations " << contact_steps);
  CHECK(contact_steps >= 2000);  // many collisions, not a trivially free flight
  CHECK((sim->linear_momentum() - p0).norm() / scale < 1e-12);
}
