// SPDX-License-Identifier: MIT
// Parallel bond (Potyondy & Cundall 2004, docs/theory.md §4.1) analytic cases on a touching pair:
// axial stiffness k̄_n A, bending k̄_n I, torsion k̄_s J, tensile and shear break at the
// analytic load. Beam-equivalent stiffness: k̄_n = E_b/L0, k̄_s = G_b/L0.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;
using Chain = test::TouchingChain;

namespace {

const double kKn = Chain::youngs / Chain::length;
const double kKs = Chain::shear_modulus() / Chain::length;

std::unique_ptr<Simulation> driven_pair(const Vec3& v_beta, const Vec3& w_alpha, const Vec3& w_beta,
                                        const nlohmann::json& params = nlohmann::json::object()) {
  return test::build(
      test::bonded_scenario({sphere(Vec3::Zero(), Chain::r, Vec3::Zero(), w_alpha, true),
                             sphere(Vec3(Chain::length, 0, 0), Chain::r, v_beta, w_beta, true)},
                            1.0001, params, "parallel_bond"));
}

double worst_relative(Simulation& sim, int steps,
                      const std::function<double(const Simulation&)>& measured,
                      const std::function<double(const Simulation&)>& expected) {
  double worst = 0.0;
  for (int n = 0; n < steps; ++n) {
    sim.step();
    const double e = expected(sim);
    if (std::abs(e) > 0) worst = std::max(worst, std::abs(measured(sim) - e) / std::abs(e));
  }
  return worst;
}

}  // namespace

TEST_CASE("Parallel bond: axial stiffness kn*A, bending kn*I, torsion ks*J", "[parallel_bond]") {
  SECTION("axial") {
    auto sim = driven_pair(Vec3(1e-3, 0, 0), Vec3::Zero(), Vec3::Zero());
    const double err = worst_relative(
        *sim, 5000, [](const Simulation& s) { return s.particles.force[1].x(); },
        [](const Simulation& s) {
          return -kKn * Chain::area() * (s.particles.position[1].x() - Chain::length);
        });
    CHECK(kKn * Chain::area() == Approx(Chain::axial_stiffness()).epsilon(1e-12));
    CHECK(err < 1e-6);
  }
  SECTION("bending by opposite rotations") {
    const double w = 10.0;
    auto sim = driven_pair(Vec3::Zero(), Vec3(0, 0, -w), Vec3(0, 0, w));
    const double err = worst_relative(
        *sim, 5000, [](const Simulation& s) { return s.particles.torque[1].z(); },
        [w](const Simulation& s) { return -kKn * Chain::inertia() * 2.0 * w * s.time(); });
    CHECK(err < 1e-6);
    CHECK(sim->particles.force[1].norm() < 1e-9 * kKn * Chain::area() * Chain::length);
  }
  SECTION("torsion") {
    const double w = 10.0;
    auto sim = driven_pair(Vec3::Zero(), Vec3::Zero(), Vec3(w, 0, 0));
    const double err = worst_relative(
        *sim, 5000, [](const Simulation& s) { return s.particles.torque[1].x(); },
        [w](const Simulation& s) { return -kKs * Chain::polar() * w * s.time(); });
    CHECK(err < 1e-6);
  }
}

TEST_CASE("Parallel bond: tensile and shear break at the analytic load", "[parallel_bond]") {
  const nlohmann::json exact = {{"breakage", true},
                                {"tensile_cov", 0.0},
                                {"shear_cov", 0.0},
                                {"tensile_strength", 35e6},
                                {"shear_strength", 15e6}};
  SECTION("tension") {
    const double v = 1e-3;
    auto sim = driven_pair(Vec3(v, 0, 0), Vec3::Zero(), Vec3::Zero(), exact);
    const auto expected = static_cast<std::uint64_t>(std::ceil(35e6 / kKn / (v * sim->dt)));
    while (sim->breaks.empty() && sim->steps() < expected + 100) sim->step();
    REQUIRE(!sim->breaks.empty());
    CHECK(std::llabs(static_cast<long long>(sim->breaks[0].step) -
                     static_cast<long long>(expected)) <= 1);
    CHECK(sim->breaks[0].event.modes == kTension);
  }
  SECTION("shear by torsion") {
    const double w = 100.0;
    auto sim = driven_pair(Vec3::Zero(), Vec3::Zero(), Vec3(w, 0, 0), exact);
    // τ = M_t R̄/J = k̄_s θ R̄ reaches 15 MPa.
    const auto expected =
        static_cast<std::uint64_t>(std::ceil(15e6 / (kKs * Chain::r) / (w * sim->dt)));
    while (sim->breaks.empty() && sim->steps() < expected + 100) sim->step();
    REQUIRE(!sim->breaks.empty());
    CHECK(std::llabs(static_cast<long long>(sim->breaks[0].step) -
                     static_cast<long long>(expected)) <= 1);
    // parallel_bond declares tension and shear only: shear is its second mode.
    REQUIRE(sim->failure_modes().size() == 2);
    CHECK(sim->failure_modes()[1].name == "shear");
    CHECK(sim->breaks[0].event.modes == mode_flag(1));
  }
  SECTION("compression never breaks a parallel bond") {
    auto sim = driven_pair(Vec3(-1e-3, 0, 0), Vec3::Zero(), Vec3::Zero(), exact);
    for (int n = 0; n < 20000; ++n) sim->step();
    CHECK(sim->breaks.empty());
  }
}
