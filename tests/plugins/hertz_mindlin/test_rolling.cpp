// SPDX-License-Identifier: MIT
// T13 (CDT rolling friction) and T14 (EPSD rolling spring) of docs/theory.md §8.
#include <catch2/catch.hpp>
#include <cmath>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

nlohmann::json plate_scenario(double mu_s, double mu_r, double restitution) {
  auto doc = test::minimal_scenario();
  doc["interactions"][1] = {{"materials", {"grain", "plate"}},
                            {"friction", mu_s},
                            {"rolling_friction", mu_r},
                            {"restitution", restitution}};
  doc["geometry"] = {{{"name", "plate"},
                      {"model", "plane"},
                      {"material", "plate"},
                      {"params", {{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}}}};
  return doc;
}

const double kR = 1e-3;
const double kEstarWall = 1.0 / ((1.0 - 0.25 * 0.25) / 15e9 + (1.0 - 0.3 * 0.3) / 7.6e9);

double static_overlap(double force) {
  return std::pow(3.0 * force / (4.0 * kEstarWall * std::sqrt(kR)), 2.0 / 3.0);
}

/// Steps `sim` and checks the EPSD moment on particle 0 (−τ_x): k_r |ω| Δt n after n steps
/// while that is below μ_r R_r F_n = m_max, then m_max (relative error < 1e-9 both), and that
/// the plateau is reached within `steps`. `each_step` may check more after every step.
template <class EachStep>
void check_epsd_moment(Simulation& sim, double k_r, double w, double dt, double m_max, int steps,
                       const EachStep& each_step) {
  test::RampThenLimit moment;
  for (int n = 1; n <= steps; ++n) {
    sim.step();
    const double m = -sim.particles.torque[0].x();
    each_step(m);
    moment.add(m, k_r * w * dt * n, m_max);
  }
  INFO("elastic max rel error " << moment.worst_ramp << ", plateau " << moment.worst_limit);
  CHECK(moment.reached_limit);
  CHECK(moment.worst_ramp < 1e-9);
  CHECK(moment.worst_limit < 1e-9);
}

}  // namespace

TEST_CASE("T13 constant directional torque decelerates a spinning sphere uniformly",
          "[hertz][rolling][T13]") {
  const double force = 1.0, mu_r = 0.1, w0 = 100.0;
  auto doc = plate_scenario(0.0, mu_r, 0.5);
  const double mass = 2500.0 * 4.0 / 3.0 * kPi * kR * kR * kR;
  const double inertia = 0.4 * mass * kR * kR;
  const double delta = static_overlap(force);
  doc["particles"]["inline"] = {sphere(Vec3(0, 0, kR - delta), kR, Vec3::Zero(), Vec3(w0, 0, 0))};
  doc["gravity"] = {0.0, 0.0, -force / mass};  // constant body force F = 1 N
  doc["time_step"] = {{"mode", "fixed"}, {"value", 1e-9}};
  auto sim = test::build(doc);

  const double lever = kR - 0.5 * delta;
  const double t_stop = inertia * w0 / (mu_r * force * lever);
  double t_half = -1.0, t_stopped = -1.0, min_w = 1e300;
  while (sim->time() < 1.2 * t_stop) {
    sim->step();
    const double w = sim->particles.angular_velocity[0].x();
    if (t_half < 0 && w <= 0.5 * w0) t_half = sim->time();
    if (t_stopped < 0 && w <= 1e-3 * w0) t_stopped = sim->time();
    if (t_stopped > 0) min_w = std::min(min_w, w);
  }
  INFO("analytic stop " << t_stop << " s, measured " << t_stopped << " s, half-speed at "
                        << t_half);
  CHECK(t_half == Approx(0.5 * t_stop).epsilon(0.005));
  CHECK(t_stopped == Approx(t_stop * (1.0 - 1e-3)).epsilon(0.005));
  CHECK(min_w >= -1e-12 * w0);  // no reversal (beyond rounding)
  CHECK(std::abs(sim->particles.angular_velocity[0].x()) < 1e-3 * w0);
}

TEST_CASE("T14 EPSD rolling spring: M = k_r θ, then the plateau μ_r R_r F_n",
          "[hertz][rolling][T14]") {
  const double mu_r = 0.1, delta = 1e-6, w = 10.0, dt = 1e-7;
  auto doc = plate_scenario(0.0, mu_r, 0.5);
  doc["contact"]["params"] = {{"rolling_model", "epsd"}, {"rolling_damping_ratio", 0.0}};
  doc["particles"]["inline"] = {
      sphere(Vec3(0, 0, kR - delta), kR, Vec3::Zero(), Vec3(w, 0, 0), true)};
  doc["time_step"] = {{"mode", "fixed"}, {"value", dt}};
  auto sim = test::build(doc);

  const double s_n = 2.0 * kEstarWall * std::sqrt(kR * delta);
  const double k_r = 2.25 * s_n * mu_r * mu_r * kR * kR;
  const double f_n = 4.0 / 3.0 * kEstarWall * std::sqrt(kR) * std::pow(delta, 1.5);
  const double m_max = mu_r * kR * f_n;
  check_epsd_moment(*sim, k_r, w, dt, m_max, 4000, [](double) {});
}

TEST_CASE("T14b EPSD between two spheres: the rolling spring's history carries over steps",
          "[hertz][rolling][T14]") {
  // Sphere 0 spins against sphere 1 at a fixed overlap (both kinematic, no sliding friction):
  // the moment grows by k_r |ω| Δt a step from the history the kernel keeps for the pair, up to
  // μ_r R* F_n, with R* = R/2 and E* = E/(2(1 − ν²)) for two grains.
  const double mu_r = 0.1, delta = 1e-6, w = 10.0, dt = 1e-7;
  auto doc = test::minimal_scenario();
  doc["interactions"][0] = {{"materials", {"grain", "grain"}},
                            {"friction", 0.0},
                            {"rolling_friction", mu_r},
                            {"restitution", 0.5}};
  doc["contact"]["params"] = {{"rolling_model", "epsd"}, {"rolling_damping_ratio", 0.0}};
  doc["particles"]["inline"] = {
      sphere(Vec3::Zero(), kR, Vec3::Zero(), Vec3(w, 0, 0), true),
      sphere(Vec3(0, 0, 2.0 * kR - delta), kR, Vec3::Zero(), Vec3::Zero(), true)};
  doc["time_step"] = {{"mode", "fixed"}, {"value", dt}};
  auto sim = test::build(doc);

  const double e_star = 15e9 / (2.0 * (1.0 - 0.25 * 0.25)), r_star = 0.5 * kR;
  const double s_n = 2.0 * e_star * std::sqrt(r_star * delta);
  const double k_r = 2.25 * s_n * mu_r * mu_r * r_star * r_star;
  const double m_max =
      mu_r * r_star * (4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(delta, 1.5));
  check_epsd_moment(*sim, k_r, w, dt, m_max, 8000, [&](double m) {    // the plateau from step 5 926
    CHECK(sim->particles.torque[1].x() == Approx(m).epsilon(1e-12));  // equal and opposite
  });
}

TEST_CASE("T13b CDT limit: four contacts together stop a rotation, never reverse it",
          "[hertz][rolling][T13]") {
  // A sphere squeezed between four frictionless plates (x = ±d, z = ±d), spinning about y.
  // Each contact's own torque μ_r F_n R would stop the rotation several times over within
  // one step; the per-particle limit scales their sum to I|w|/Δt, so w comes to rest.
  const double force = 1.0;
  const double delta = static_overlap(force);
  const double d = kR - delta;
  const auto run = [&](double mu_r, double w0, int steps) {
    auto doc = plate_scenario(0.0, mu_r, 0.5);
    doc["geometry"] = nlohmann::json::array();
    for (const auto& [axis, sign] : {std::pair{0, 1}, {0, -1}, {2, 1}, {2, -1}}) {
      std::vector<double> point{0, 0, 0}, normal{0, 0, 0};
      point[axis] = -sign * d;
      normal[axis] = sign;
      doc["geometry"].push_back({{"name", "plate" + std::to_string(doc["geometry"].size())},
                                 {"model", "plane"},
                                 {"material", "plate"},
                                 {"params", {{"point", point}, {"normal", normal}}}});
    }
    doc["particles"]["inline"] = {sphere(Vec3::Zero(), kR, Vec3::Zero(), Vec3(0, w0, 0))};
    doc["time_step"] = {{"mode", "fixed"}, {"value", 1e-9}};
    auto sim = test::build(doc);
    std::vector<double> w;
    for (int n = 0; n < steps; ++n) {
      sim->step();
      w.push_back(sim->particles.angular_velocity[0].y());
    }
    return std::pair{w, sim->particles.inertia[0]};
  };

  SECTION("a large rolling friction stops the sphere in the first step and holds it") {
    const double w0 = 0.01;
    const auto [w, inertia] = run(0.5, w0, 50);
    // Each contact alone stops the rotation within a step; limited one by one, the four
    // would reverse it (w = −3 w0).
    REQUIRE(0.5 * force * kR * 1e-9 / inertia > 10.0 * w0);
    // Full-step values: w0/4 after the first step (the t = 0 loads act for half a step), then
    // rest; never negative.
    CHECK(w[0] == Approx(0.25 * w0).epsilon(1e-9));
    for (std::size_t n = 1; n < w.size(); ++n) CHECK(std::abs(w[n]) <= 1e-12 * w0);
  }
  SECTION("below the limit the four torques add: deceleration 4 μ_r F_n R / I") {
    // Also checks that frictionless contacts (μ_s = 0) carry no tangential dashpot load.
    const double mu_r = 1e-4, w0 = 100.0;
    const auto [w, inertia] = run(mu_r, w0, 1000);
    const double lever = kR - 0.5 * delta;
    const double rate = 4.0 * mu_r * force * lever / inertia;  // rad/s²
    REQUIRE(rate * 1000e-9 < 0.5 * w0);                        // still spinning at the end
    CHECK((w0 - w.back()) / 1000e-9 == Approx(rate).epsilon(0.01));
  }
}
