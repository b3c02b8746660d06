// SPDX-License-Identifier: MIT
// Timoshenko beam bond failure, docs/theory.md §8: T7 (tension), T7b (compression), T7c (shear by
// torsion), T7d (bending → tension), T8 (strength statistics); bonded pairs get no
// Hertz–Mindlin force until the bond breaks.
#include <catch2/catch.hpp>
#include <cmath>
#include <pelletdem/bond_strength.hpp>
#include <set>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;
using Chain = test::TouchingChain;

namespace {

const nlohmann::json kExactStrengths = {{"breakage", true},         {"tensile_cov", 0.0},
                                        {"compressive_cov", 0.0},   {"shear_cov", 0.0},
                                        {"tensile_strength", 35e6}, {"compressive_strength", 70e6},
                                        {"shear_strength", 15e6}};

/// A clamped α and a kinematic β with the given motion; returns the simulation. `options` are
/// further bond parameters (failure-criterion choices, other strengths).
std::unique_ptr<Simulation> driven_pair(const Vec3& v_beta, const Vec3& w_alpha, const Vec3& w_beta,
                                        const nlohmann::json& options = nlohmann::json::object()) {
  nlohmann::json params = kExactStrengths;
  for (const auto& [k, v] : options.items()) params[k] = v;
  auto doc =
      test::bonded_scenario({sphere(Vec3::Zero(), Chain::r, Vec3::Zero(), w_alpha, true),
                             sphere(Vec3(Chain::length, 0, 0), Chain::r, v_beta, w_beta, true)},
                            1.0001, params);
  return test::build(doc);
}

/// Runs until the bond breaks; returns the break step (0 if it never broke).
std::uint64_t run_to_break(Simulation& sim, std::uint64_t max_steps) {
  while (sim.steps() < max_steps && sim.breaks.empty()) sim.step();
  return sim.breaks.empty() ? 0 : sim.breaks.front().step;
}

/// First step n at which the analytic load `per_step · n` reaches `limit`.
std::uint64_t analytic_step(double limit, double per_step) {
  return static_cast<std::uint64_t>(std::ceil(limit / per_step));
}

/// Runs to the first break and checks it comes within one step of `expected` (the analytic step
/// of the limit; ±1 for where the limit falls inside a step) with exactly the `modes` flags.
void check_break_at(Simulation& sim, std::uint64_t expected, std::uint8_t modes,
                    std::uint64_t margin = 100) {
  const auto step = run_to_break(sim, expected + margin);
  REQUIRE(step > 0);
  CHECK(std::llabs(static_cast<long long>(step) - static_cast<long long>(expected)) <= 1);
  CHECK(sim.breaks.front().event.modes == modes);
}

}  // namespace

TEST_CASE("T7 tensile break at the analytic elongation, tension flag only", "[bond][T7]") {
  const double v = 1e-3;
  auto sim = driven_pair(Vec3(v, 0, 0), Vec3::Zero(), Vec3::Zero());
  const double elongation = 35e6 * Chain::length / Chain::youngs;
  CHECK(elongation == Approx(25.45e-6).epsilon(2e-4));
  const auto expected = analytic_step(elongation, v * sim->dt);
  const auto step = run_to_break(*sim, expected + 100);
  REQUIRE(step > 0);
  CHECK(std::llabs(static_cast<long long>(step) - static_cast<long long>(expected)) <= 1);
  const auto& e = sim->breaks.front().event;
  CHECK(e.modes == kTension);
  CHECK(e.measure[0] * Chain::area() == Approx(4.398).epsilon(2e-3));
}

TEST_CASE("T7 with many bonds: each breaking bond is reported, wherever it falls in the scan",
          "[bond][T7]") {
  // 29 separate pairs, bonds 0–28: the break scan reads eight flags a word and skips a clear
  // word, so these are three full words and a tail of five. Pairs 8 and 15 (the edges of the
  // second word, after a clear first one), 24 (the tail's first, after a clear third word) and
  // 28 (the last) are pulled apart at the T7 speed, the others held: exactly those four break,
  // at the analytic step, in tension. (A scan that skipped one flag too many misses 8 and 24.)
  const double v = 1e-3;
  const std::set<std::size_t> pulled{8, 15, 24, 28};
  nlohmann::json spheres = nlohmann::json::array();
  for (std::size_t k = 0; k < 29; ++k) {
    const Vec3 at(0.0, 10.0 * Chain::r * static_cast<double>(k), 0.0);
    const Vec3 speed = pulled.count(k) ? Vec3(v, 0, 0) : Vec3::Zero();
    spheres.push_back(sphere(at, Chain::r, Vec3::Zero(), Vec3::Zero(), true));
    spheres.push_back(sphere(at + Vec3(Chain::length, 0, 0), Chain::r, speed, Vec3::Zero(), true));
  }
  auto sim = test::build(test::bonded_scenario(spheres, 1.0001, kExactStrengths));
  const auto expected = analytic_step(35e6 * Chain::length / Chain::youngs, v * sim->dt);
  run_to_break(*sim, expected + 100);
  REQUIRE(sim->bonds.size() == 29);
  REQUIRE(sim->breaks.size() == pulled.size());
  std::set<std::size_t> broken;
  for (const auto& record : sim->breaks) {
    // The pair, from its first particle's height (the kernel may reorder the particles).
    const double y = sim->particles.position[sim->bonds.first[record.event.bond]].y();
    broken.insert(static_cast<std::size_t>(std::lround(y / (10.0 * Chain::r))));
    CHECK(record.step == sim->breaks.front().step);
    CHECK(record.event.modes == kTension);
  }
  CHECK(broken == pulled);
  CHECK(std::llabs(static_cast<long long>(sim->breaks.front().step) -
                   static_cast<long long>(expected)) <= 1);
}

TEST_CASE("T7b compressive break, compression flag only", "[bond][T7b]") {
  const double v = 1e-3;
  auto sim = driven_pair(Vec3(-v, 0, 0), Vec3::Zero(), Vec3::Zero());
  const auto expected = analytic_step(70e6 * Chain::length / Chain::youngs, v * sim->dt);
  check_break_at(*sim, expected, kCompression);
  CHECK(sim->breaks.front().event.measure[1] * Chain::area() == Approx(8.796).epsilon(2e-3));
}

TEST_CASE("T7c shear-mode break under torsion, shear flag only", "[bond][T7c]") {
  const double w = 100.0;
  auto sim = driven_pair(Vec3::Zero(), Vec3::Zero(), Vec3(w, 0, 0));
  const double moment = 15e6 * Chain::polar() / Chain::r;
  CHECK(moment == Approx(1.885e-4).epsilon(2e-4));
  const double torsion_stiffness = Chain::shear_modulus() * Chain::polar() / Chain::length;
  CHECK(torsion_stiffness == Approx(1.3291e-3).epsilon(1e-4));
  const auto expected = analytic_step(moment / torsion_stiffness, w * sim->dt);
  check_break_at(*sim, expected, kShear);
}

TEST_CASE("T7d bending break by opposite end rotations, tension flag only", "[bond][T7d]") {
  const double w = 50.0;
  auto sim = driven_pair(Vec3::Zero(), Vec3(0, 0, -w), Vec3(0, 0, w));
  const double moment = 35e6 * Chain::inertia() / Chain::r;
  CHECK(moment == Approx(2.199e-4).epsilon(2e-4));
  const double k = Chain::youngs * Chain::inertia() / Chain::length;  // end moment = k Δθ
  const auto expected = analytic_step(moment / k, 2.0 * w * sim->dt);
  check_break_at(*sim, expected, kTension);
}

TEST_CASE("T7e the three bending-moment definitions of the failure check (A11 options)",
          "[bond][T7e]") {
  // α clamped, β rotated about z at w: the end moments are M_β = k (4+Φ)/(1+Φ) θ and
  // M_α = k (2−Φ)/(1+Φ) θ with k = E I/L (docs/theory.md §3.2), so the tensile limit
  // M r/I = S_T is reached at θ* = S_T I/(r c) with c the definition's moment per radian.
  const double w = 50.0;
  const double k = Chain::youngs * Chain::inertia() / Chain::length;
  const double phi = Chain::phi();
  const double near = k * (4.0 + phi) / (1.0 + phi), far = k * (2.0 - phi) / (1.0 + phi);
  const double limit_moment = 35e6 * Chain::inertia() / Chain::r;
  for (const auto& [name, per_radian] :
       {std::pair<const char*, double>{"larger_end", std::max(std::fabs(near), std::fabs(far))},
        {"mean_of_ends", 0.5 * (std::fabs(near) + std::fabs(far))},
        {"mid_span", k}}) {  // the relative-rotation moment E I Δθ/L0, independent of Φ
    INFO(name);
    auto sim = driven_pair(Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, w), {{"bending_moment", name}});
    const auto expected = analytic_step(limit_moment / per_radian, w * sim->dt);
    check_break_at(*sim, expected, kTension, 1000);
  }
}

TEST_CASE("T7f shear stress V/A or the solid-circle peak 4V/(3A)", "[bond][T7f]") {
  // β moved sideways by d: V = 12 k d/(L²(1+Φ)) and both end moments 6 k d/(L(1+Φ)), so
  // τ/σ_t = c_V r/(2L) = c_V/4; with S_S = 5 MPa the shear limit comes first (σ_t ≤ 20 MPa
  // < S_T), at d* = S_S A (L²(1+Φ))/(12 k c_V).
  const double v = 1e-3;
  const double k = Chain::youngs * Chain::inertia() / Chain::length;
  const double shear_stiffness = 12.0 * k / (Chain::length * Chain::length * (1.0 + Chain::phi()));
  std::uint64_t steps[2] = {0, 0};
  int n = 0;
  for (const auto& [name, factor] :
       {std::pair<const char*, double>{"mean", 1.0}, {"solid_circle_peak", 4.0 / 3.0}}) {
    INFO(name);
    auto sim = driven_pair(Vec3(0, v, 0), Vec3::Zero(), Vec3::Zero(),
                           {{"shear_stress", name}, {"shear_strength", 5e6}});
    const double d = 5e6 * Chain::area() / (factor * shear_stiffness);
    const auto expected = analytic_step(d, v * sim->dt);
    const auto step = run_to_break(*sim, 2 * expected);
    REQUIRE(step > 0);
    // The chord turns by d/L ≈ 0.04 rad on the way: 0.2 % is the geometric nonlinearity.
    CHECK(static_cast<double>(step) == Approx(static_cast<double>(expected)).epsilon(2e-3));
    CHECK(sim->breaks.front().event.modes == kShear);
    steps[n++] = step;
  }
  CHECK(static_cast<double>(steps[1]) / static_cast<double>(steps[0]) ==
        Approx(0.75).epsilon(2e-3));
}

namespace {

/// Counts the normal draws so the rejection rate can be measured.
struct CountingRng {
  Rng rng{2024};
  std::size_t draws = 0;
  double normal() {
    ++draws;
    return rng.normal();
  }
};

}  // namespace

TEST_CASE("T8 strength statistics: truncated normal by rejection, and clamping", "[bond][T8]") {
  const double mean = 35e6, cov = 0.8;
  const int n = 1000000;
  SECTION("rejection") {
    CountingRng rng;
    double sum = 0.0, sum2 = 0.0, lo = 1e300, hi = -1e300;
    for (int k = 0; k < n; ++k) {
      const double s = draw_strength(rng, mean, cov, StrengthTruncation::reject);
      sum += s;
      sum2 += s * s;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    const double m = sum / n;
    const double sd = std::sqrt(sum2 / n - m * m);
    const double rejected = 1.0 - static_cast<double>(n) / static_cast<double>(rng.draws);
    INFO("mean " << m / mean << " S, std " << sd / mean << " S, rejection " << rejected);
    CHECK(lo >= 0.0);
    CHECK(hi <= 2.0 * mean);
    CHECK(m == Approx(mean).epsilon(0.003));
    CHECK(sd == Approx(0.519 * mean).epsilon(0.01));
    CHECK(rejected == Approx(0.211).epsilon(0.01));
  }
  SECTION("clamp") {
    Rng rng(7);
    int at_zero = 0, at_top = 0;
    for (int k = 0; k < n; ++k) {
      const double s = draw_strength(rng, mean, cov, StrengthTruncation::clamp);
      REQUIRE(s >= 0.0);
      REQUIRE(s <= 2.0 * mean);
      at_zero += s == 0.0;
      at_top += s == 2.0 * mean;
    }
    // P(|N| > 1/0.8) = 2·(1 − Φ(1.25)) = 0.2113: 10.6 % at each bound.
    CHECK(at_zero / double(n) == Approx(0.1056).epsilon(0.02));
    CHECK(at_top / double(n) == Approx(0.1056).epsilon(0.02));
  }
}

TEST_CASE("A bonded pair never receives a Hertz-Mindlin force, and after breaking it does",
          "[bond][hertz]") {
  // Push β into α: the physical spheres overlap while the bond holds.
  const double v = 1e-3;
  auto sim = driven_pair(Vec3(-v, 0, 0), Vec3::Zero(), Vec3::Zero());
  bool overlapped_while_bonded = false;
  while (sim->breaks.empty() && sim->steps() < 2000000) {
    sim->step();
    REQUIRE(sim->pair_contacts().size() == 0);
    const double overlap =
        2.0 * Chain::r - (sim->particles.position[1] - sim->particles.position[0]).norm();
    if (overlap > 0.0 && sim->breaks.empty()) {
      overlapped_while_bonded = true;
      // The whole axial load is the beam's: E_b A/L0 · (L0 − L).
      REQUIRE(sim->particles.force[1].x() ==
              Approx(Chain::axial_stiffness() * overlap).epsilon(1e-6));
    }
  }
  CHECK(overlapped_while_bonded);
  REQUIRE(!sim->breaks.empty());
  sim->step();  // the neighbour list now admits the pair
  sim->step();
  CHECK(sim->pair_contacts().size() == 1);
  CHECK(sim->pair_contacts().tangential_spring[0].norm() == 0.0);  // fresh history
}

TEST_CASE("contact_while_bonded adds the Hertz force of overlapping bonded spheres (A3 option)",
          "[bond][hertz]") {
  // Two kinematic bonded spheres at rest at overlap δ: the bond is unstrained (L = L0), so
  // the only load is Hertz's F = 4/3 E* sqrt(R*) δ^1.5 when the option is on, and none when off.
  const double delta = 2e-5;
  const double e_star = 15e9 / (2.0 * (1.0 - 0.25 * 0.25));
  const double hertz = 4.0 / 3.0 * e_star * std::sqrt(0.5 * Chain::r) * std::pow(delta, 1.5);
  for (const bool on : {false, true}) {
    auto doc = test::bonded_scenario(
        {sphere(Vec3::Zero(), Chain::r, Vec3::Zero(), Vec3::Zero(), true),
         sphere(Vec3(2.0 * Chain::r - delta, 0, 0), Chain::r, Vec3::Zero(), Vec3::Zero(), true)},
        1.0001, kExactStrengths);
    doc["bond"]["contact_while_bonded"] = on;
    auto sim = test::build(doc);
    REQUIRE(sim->bonds.size() == 1);
    CHECK(sim->pair_contacts().size() == (on ? 1u : 0u));
    CHECK(sim->particles.force[1].x() == Approx(on ? hertz : 0.0).epsilon(1e-12).margin(1e-12));
    CHECK((sim->particles.force[0] + sim->particles.force[1]).norm() < 1e-12 * hertz);
  }
}
