// SPDX-License-Identifier: MIT
// Timoshenko beam bond dynamics, docs/theory.md §8: T9 (energy, undamped), T10 (axial chain
// frequency), T11 (axial wave speed), T15 (time-step stability limit bracketed).
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <pelletdem/error.hpp>
#include <pelletdem/random.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;
using Chain = test::TouchingChain;

namespace {

nlohmann::json straight_chain(int count) {
  nlohmann::json spheres = nlohmann::json::array();
  for (int k = 0; k < count; ++k)
    spheres.push_back(sphere(Vec3(k * Chain::length, 0, 0), Chain::r));
  return spheres;
}

double total_energy(const Simulation& sim) {
  return sim.kinetic_energy() + sim.bond_energy();
}

/// Random small velocities and spins with zero net momentum and zero net angular velocity.
void excite(Simulation& sim, std::uint64_t seed, double speed, double spin) {
  Rng rng(seed);
  Vec3 mean_v = Vec3::Zero();
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    sim.particles.velocity[i] =
        speed * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    sim.particles.angular_velocity[i] =
        spin * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    mean_v += sim.particles.velocity[i];
  }
  mean_v /= static_cast<double>(sim.particles.size());
  for (auto& v : sim.particles.velocity) v -= mean_v;
}

}  // namespace

TEST_CASE("T9 energy is conserved by an undamped free bonded chain", "[bond][T9]") {
  nlohmann::json spheres = nlohmann::json::array();
  for (int k = 0; k < 6; ++k)
    spheres.push_back(sphere(Vec3(k * 0.398e-3, (k % 2 ? 0.03e-3 : -0.03e-3), 0), Chain::r));
  auto doc = test::bonded_scenario(spheres, 1.1);
  auto probe = test::build(doc);
  REQUIRE(probe->bonds.size() == 5);
  doc["time_step"] = {{"mode", "fixed"}, {"value", 0.05 * probe->dt_bond_limit()}};
  auto sim = test::build(doc);
  excite(*sim, 11, 1e-3, 1.0);
  const double e0 = total_energy(*sim);
  double worst = 0.0, first_half = 0.0, second_half = 0.0;
  const int steps = 100000;
  for (int n = 1; n <= steps; ++n) {
    sim->step();
    const double de = (total_energy(*sim) - e0) / e0;
    worst = std::max(worst, std::abs(de));
    (n <= steps / 2 ? first_half : second_half) += de / (steps / 2);
  }
  INFO("max |dE|/E0 " << worst << ", mean drift first half " << first_half << ", second half "
                      << second_half);
  CHECK(worst < 1e-3);
  CHECK(std::abs(second_half - first_half) < 2e-4);  // no secular trend
}

TEST_CASE("T10 first axial mode of a free-free chain", "[bond][T10]") {
  const int count = 20;
  auto sim = test::build(test::bonded_scenario(straight_chain(count)));
  REQUIRE(sim->bonds.size() == count - 1);
  const double k = Chain::axial_stiffness(), m = Chain::mass();
  const double omega = 2.0 * std::sqrt(k / m) * std::sin(kPi / (2.0 * count));
  CHECK(omega == Approx(2.2536e5).epsilon(5e-5));
  // Mode shape u_j = A cos(π (j + ½)/N), started as a velocity field (a quarter period in).
  for (int j = 0; j < count; ++j) {
    sim->particles.velocity[static_cast<std::size_t>(j)] =
        Vec3(1e-3 * std::cos(kPi * (j + 0.5) / count), 0, 0);
  }
  std::vector<double> crossings;
  double previous = sim->particles.velocity[0].x();
  double previous_t = 0.0;
  while (crossings.size() < 9) {
    sim->step();
    const double v = sim->particles.velocity[0].x();
    if ((previous > 0) != (v > 0))
      crossings.push_back(previous_t + (sim->time() - previous_t) * previous / (previous - v));
    previous = v;
    previous_t = sim->time();
    REQUIRE(sim->time() < 1e-3);
  }
  const double period = (crossings.back() - crossings.front()) / 4.0;  // 8 half periods
  const double measured = 2.0 * kPi / period;
  INFO("omega_1 measured " << measured << " rad/s, theory " << omega);
  CHECK(measured == Approx(omega).epsilon(0.005));
}

TEST_CASE("T11 long-wave axial speed in a 200-sphere chain", "[bond][T11]") {
  const int count = 200;
  auto sim = test::build(test::bonded_scenario(straight_chain(count)));
  const double c = Chain::length * std::sqrt(Chain::axial_stiffness() / Chain::mass());
  CHECK(c == Approx(574.5).epsilon(2e-4));
  // Smooth Gaussian velocity pulse (σ = 10 L) centred on sphere 40; it splits into two halves.
  for (int j = 0; j < count; ++j) {
    const double s = (j - 40) / 10.0;
    sim->particles.velocity[static_cast<std::size_t>(j)] =
        Vec3(1e-3 * std::exp(-0.5 * s * s), 0, 0);
  }
  // The right-going half passes sphere 80 at 40 L/c and sphere 160 at 120 L/c; the left-going
  // half, reflected at the free end, arrives 80 L/c later at each: peaks are taken in windows.
  const std::size_t a = 80, b = 160;
  const double unit = Chain::length / c;
  double best_a = 0, t_a = 0, best_b = 0, t_b = 0;
  while (sim->time() < 160 * unit) {
    sim->step();
    const double t = sim->time();
    if (t < 80 * unit && sim->particles.velocity[a].x() > best_a)
      best_a = sim->particles.velocity[a].x(), t_a = t;
    if (t > 80 * unit && sim->particles.velocity[b].x() > best_b)
      best_b = sim->particles.velocity[b].x(), t_b = t;
  }
  const double measured = (b - a) * Chain::length / (t_b - t_a);
  INFO("wave speed " << measured << " m/s, theory " << c);
  CHECK(measured == Approx(c).epsilon(0.02));
}

namespace {

/// Exact highest angular frequency of an isolated two-sphere bond: the 12×12 generalised
/// eigenproblem K v = ω² M v, with K assembled here from docs/theory.md §3.2 (independently of the
/// plugin).
double exact_omega_max() {
  const double e = Chain::youngs, nu = Chain::poisson, len = Chain::length;
  const double k = e * Chain::inertia() / len, phi = Chain::phi(), c = 1.0 + phi;
  Eigen::Matrix3d k1 =
      Eigen::Vector3d(e * Chain::area() / len, 12 * k / (len * len * c), 12 * k / (len * len * c))
          .asDiagonal();
  Eigen::Matrix3d k2 = Eigen::Matrix3d::Zero();
  k2(1, 2) = -6 * k / (len * c);
  k2(2, 1) = 6 * k / (len * c);
  Eigen::Matrix3d k3 =
      Eigen::Vector3d(k / (1 + nu), k * (4 + phi) / c, k * (4 + phi) / c).asDiagonal();
  Eigen::Matrix3d k4 =
      Eigen::Vector3d(-k / (1 + nu), k * (2 - phi) / c, k * (2 - phi) / c).asDiagonal();
  Eigen::Matrix<double, 12, 12> kk;
  kk << k1, -k2, -k1, -k2, k2, k3, -k2, k4, -k1, k2, k1, k2, k2, k4, -k2, k3;
  Eigen::Matrix<double, 12, 1> inv_sqrt_m;
  const double m = Chain::mass(), inertia = 0.4 * m * Chain::r * Chain::r;
  inv_sqrt_m << Eigen::Vector3d::Constant(1 / std::sqrt(m)),
      Eigen::Vector3d::Constant(1 / std::sqrt(inertia)),
      Eigen::Vector3d::Constant(1 / std::sqrt(m)),
      Eigen::Vector3d::Constant(1 / std::sqrt(inertia));
  const Eigen::Matrix<double, 12, 12> a = inv_sqrt_m.asDiagonal() * kk * inv_sqrt_m.asDiagonal();
  REQUIRE((kk - kk.transpose()).norm() < 1e-9 * kk.norm());
  return std::sqrt(
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>>(a).eigenvalues().maxCoeff());
}

/// Largest energy ratio E/E0 over the run, or infinity if the run blew up.
/// A softer particle material keeps the Rayleigh limit (a contact criterion) above the bond limit.
nlohmann::json isolated_bond() {
  auto doc = test::bonded_scenario(
      {sphere(Vec3::Zero(), Chain::r), sphere(Vec3(Chain::length, 0, 0), Chain::r)});
  doc["materials"]["grain"]["youngs_modulus"] = 0.5e9;
  return doc;
}

double energy_growth(double dt_factor, double critical) {
  auto doc = isolated_bond();
  doc["time_step"] = {{"mode", "fixed"}, {"value", 0.5 * critical}};
  auto sim = test::build(doc);
  sim->dt = dt_factor * critical;  // past the kernel's refusal, to see the instability itself
  excite(*sim, 3, 1e-4, 10.0);
  const double e0 = total_energy(*sim);
  double worst = 1.0;
  try {
    for (int n = 0; n < 20000; ++n) {
      sim->step();
      worst = std::max(worst, total_energy(*sim) / e0);
      if (worst > 1e6) break;
    }
  } catch (const RunError&) {
    return std::numeric_limits<double>::infinity();
  }
  return worst;
}

}  // namespace

TEST_CASE("T15 time-step stability bracketed around 2/omega_max", "[bond][T15]") {
  const double omega = exact_omega_max();
  const double critical = 2.0 / omega;
  auto sim = test::build(test::bonded_scenario(
      {sphere(Vec3::Zero(), Chain::r), sphere(Vec3(Chain::length, 0, 0), Chain::r)}));
  INFO("exact critical step " << critical << " s, kernel estimate " << sim->dt_bond_limit()
                              << " s");
  CHECK(sim->dt_bond_limit() <= critical * (1.0 + 1e-9));         // the estimate is safe
  CHECK(sim->dt_bond_limit() == Approx(critical).epsilon(1e-6));  // and exact for one bond (z = 1)
  CHECK(energy_growth(0.95, critical) < 10.0);
  CHECK(energy_growth(1.05, critical) > 1e6);
  // A fixed step above the bond limit is refused before anything runs.
  auto doc = isolated_bond();
  doc["time_step"] = {{"mode", "fixed"}, {"value", 1.05 * critical}};
  try {
    test::build(doc);
    FAIL("an unstable fixed time step was accepted");
  } catch (const InputError& e) {
    CHECK(e.pointer() == "/time_step/value");
    CHECK_THAT(e.rule(), Catch::Contains("bond stability limit"));
  }
}

TEST_CASE("Stiffness-proportional bond damping removes the energy of a vibrating bond",
          "[bond][damping]") {
  auto undamped = test::build(test::bonded_scenario(straight_chain(2)));
  auto damped = test::build(
      test::bonded_scenario(straight_chain(2), 1.0001,
                            {{"damping", {{"type", "stiffness_proportional"}, {"ratio", 0.1}}}}));
  // The damped critical step shrinks by sqrt(1 + ξ²) − ξ (docs/theory.md §3.4).
  CHECK(damped->dt_bond_limit() ==
        Approx(undamped->dt_bond_limit() * (std::sqrt(1.01) - 0.1)).epsilon(1e-9));
  for (auto* sim : {undamped.get(), damped.get()}) {  // pure axial vibration, no rigid motion
    sim->particles.velocity[0] = Vec3(-1e-3, 0, 0);
    sim->particles.velocity[1] = Vec3(1e-3, 0, 0);
  }
  const double e0 = total_energy(*damped);
  for (int n = 0; n < 20000; ++n) {
    undamped->step();
    damped->step();
  }
  CHECK(total_energy(*undamped) == Approx(e0).epsilon(0.01));
  CHECK(total_energy(*damped) < 0.05 * e0);
  CHECK(damped->linear_momentum().norm() < 1e-9 * Chain::mass() * 1e-3);
}
