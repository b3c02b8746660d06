// SPDX-License-Identifier: MIT
// The impact protocol (docs/theory.md §7.8): a sphere's rebound against the plate's restitution
// and Hertz's contact time, momentum balance of an unbreakable block at a random orientation,
// and a bonded pair that breaks above and survives below its analytic critical speed.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <pelletdem/error.hpp>
#include <pelletdem/fragments.hpp>
#include <pelletdem/impact_protocol.hpp>
#include <pelletdem/json_file.hpp>
#include <pelletdem/run_driver.hpp>
#include <sstream>
#include <stdexcept>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

/// Runs `doc` to its end into a fresh temporary directory; returns the summary.
nlohmann::json run_impact(const nlohmann::json& doc, const std::string& name) {
  auto scenario = load_scenario(doc, ".", test::builtin_registry());
  auto run = build_run(scenario, test::builtin_registry());
  RunOptions options;
  options.out_dir = test::scratch_dir("pelletdem_impact_" + name);
  options.quiet = true;
  options.overwrite = true;
  return run_simulation(scenario, run, options);
}

/// One sphere (r = 1 mm, E = 15 GPa, ν = 0.25, ρ = 2500) at `speed` onto a plate
/// (E = 7.6 GPa, ν = 0.3) with restitution `e`, frictionless.
nlohmann::json sphere_on_plate(double speed, double e) {
  auto doc = test::minimal_scenario();
  doc["particles"]["inline"] = {sphere(Vec3::Zero(), 1e-3)};
  doc["interactions"][1]["restitution"] = e;
  doc["interactions"][1]["friction"] = 0.0;
  doc["protocol"] = {{"type", "impact"}, {"plate_material", "plate"}, {"impact_velocity", speed}};
  doc["stop"] = {{"end_time", 1.0}};
  doc["output"] = {{"vtk_frames", 0}};
  return doc;
}

/// Hertz's contact time of a sphere on a half-space, 2.87 (m²/(R E*² v))^(1/5).
double hertz_contact_time(double m, double r, double e_star, double v) {
  return 2.87 * std::pow(m * m / (r * e_star * e_star * v), 0.2);
}

}  // namespace

TEST_CASE("Impact: a sphere rebounds with the plate's restitution after Hertz's contact time",
          "[impact]") {
  const double m = 2500.0 * 4.0 / 3.0 * kPi * 1e-9;
  const double e_star = 1.0 / ((1.0 - 0.25 * 0.25) / 15e9 + (1.0 - 0.3 * 0.3) / 7.6e9);
  for (const double e : {0.3, 0.5, 0.9}) {
    for (const double v : {0.5, 5.0}) {
      INFO("restitution " << e << ", speed " << v << " m/s");
      const auto s = run_impact(sphere_on_plate(v, e), "sphere");
      CHECK(s["status"] == "no_failure");
      CHECK(s["stop_reason"] == "rebound");
      // The damping of docs/theory.md §2 gives restitution e as dt → 0 (T2b: 1 % at t_c/200);
      // at the automatic step (about t_c/30 here) within 2 % for e ≥ 0.5, 4 % at e = 0.3
      // (0.2904; 0.2989 at a fifth of the step).
      CHECK(s["restitution_largest_fragment"].get<double>() ==
            Approx(e).epsilon(e < 0.5 ? 0.04 : 0.02));
      // It touches after gap/v (1e-4 m default), within one sample.
      CHECK(s["first_contact_time_s"].get<double>() == Approx(1e-4 / v).margin(1.5e-6));
      if (e == 0.9) {  // nearly elastic: Hertz's contact time within 3 % and one step each end
        const double t_c = hertz_contact_time(m, 1e-3, e_star, v);
        CHECK(s["contact_duration_s"].get<double>() ==
              Approx(t_c).margin(0.03 * t_c + 2.0 * s["dt_s"].get<double>()));
      }
      // Hertz's largest force of an elastic impact, (4/3) E* √R δ^(3/2) at the deepest overlap
      // δ = (15 m v² / (16 E* √R))^(2/5); damping lowers it.
      const double k_h = 4.0 / 3.0 * e_star * std::sqrt(1e-3);
      const double depth = std::pow(15.0 * m * v * v / (16.0 * e_star * std::sqrt(1e-3)), 0.4);
      const double f_elastic = k_h * std::pow(depth, 1.5);
      CHECK(s["max_contact_force_N"].get<double>() < 1.01 * f_elastic);
      if (e == 0.9) CHECK(s["max_contact_force_N"].get<double>() > 0.9 * f_elastic);
    }
  }
}

TEST_CASE("Impact: an unbreakable block conserves momentum and takes the plate's impulse",
          "[impact]") {
  nlohmann::json spheres = nlohmann::json::array();
  const double r = 0.2e-3;
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) spheres.push_back(sphere(2.0 * r * Vec3(x, y, z), r));
  auto doc = test::bonded_scenario(spheres, 1.0001, {{"breakage", false}});
  test::add_steel_plates(doc);
  doc["interactions"].back()["restitution"] = 0.5;
  doc["protocol"] = {{"type", "impact"},       {"plate_material", "steel"},
                     {"impact_velocity", 2.0}, {"orientation", "random"},
                     {"orientation_seed", 7},  {"gap", 2e-5}};
  doc["stop"] = {{"end_time", 1.0}};
  doc["output"] = {{"vtk_frames", 0}};
  auto scenario = load_scenario(doc, ".", test::builtin_registry());
  auto run = build_run(scenario, test::builtin_registry());
  Simulation& sim = *run.simulation;
  const auto& protocol = dynamic_cast<const ImpactProtocol&>(*run.protocol);
  const Vec3 d = protocol.direction();
  double mass = 0.0;
  for (double mi : sim.particles.mass) mass += mi;
  // Launched along d as a rigid body, and no momentum lost or made before the touch.
  CHECK((sim.linear_momentum() - mass * 2.0 * d).norm() < 1e-12 * mass * 2.0);
  Vec3 centre = Vec3::Zero();
  for (std::size_t i = 0; i < sim.particles.size(); ++i)
    centre += sim.particles.mass[i] * sim.particles.position[i] / mass;
  CHECK((sim.angular_momentum() - centre.cross(mass * 2.0 * d)).norm() < 1e-12 * mass * 2.0 * r);
  for (int k = 0; k < 5; ++k) sim.step();
  CHECK((sim.linear_momentum() - mass * 2.0 * d).norm() < 1e-12 * mass * 2.0);

  RunOptions options;
  options.out_dir = test::scratch_dir("pelletdem_impact_block");
  options.quiet = true;
  options.overwrite = true;
  const auto s = run_simulation(scenario, run, options);
  CHECK(s["status"] == "no_failure");
  CHECK(s["bonds_broken"] == 0);
  CHECK(s["fragments"]["count"] == 1);
  // Momentum along the plate normal changes by the plate's impulse ∫F dt (impact.csv, each row
  // the force averaged over its interval of 1 µs): within 1 %.
  std::ifstream csv(options.out_dir / "impact.csv");
  std::string line;
  std::getline(csv, line);
  double impulse = 0.0, t_prev = 0.0;
  while (std::getline(csv, line)) {
    std::stringstream row(line);
    std::string t, f;
    std::getline(row, t, ',');
    std::getline(row, f, ',');
    impulse += std::stod(f) * (std::stod(t) - t_prev);
    t_prev = std::stod(t);
  }
  const double rebound = s["restitution_largest_fragment"].get<double>() * 2.0;
  CHECK(mass * (2.0 + rebound) == Approx(impulse).epsilon(0.01));
  // A stiff unbreakable body rebounds with less than the contact restitution (some energy goes
  // into rotation and bond vibration), but keeps a rebound: (0.2, 0.5].
  CHECK(s["restitution_largest_fragment"].get<double>() > 0.2);
  CHECK(s["restitution_largest_fragment"].get<double>() <= 0.5 * 1.02);
}

TEST_CASE("Impact: a bonded pair breaks above and survives below its critical speed", "[impact]") {
  // Two spheres (r = 1 mm, m = 1.047e-5 kg) bonded along the impact axis by a soft beam
  // (E_b = 1e4 Pa, k = E_b A/L0 = 15.7 N/m), which rings 60× slower than the lower sphere's
  // Hertz contact lasts. So the lower sphere rebounds at −e v at once and the pair's relative
  // speed (1 + e) v turns into bond compression at a quarter period of the reduced mass m/2:
  // N_max = (1 + e) v sqrt(k m / 2), and the bond breaks in compression when N_max/A ≥ S_C:
  //   v_crit = S_C A / ((1 + e) sqrt(k m / 2)).
  const double r = 1e-3, e = 0.5, e_b = 1e4, s_c = 2000.0;
  const double m = 2500.0 * 4.0 / 3.0 * kPi * r * r * r, area = kPi * r * r;
  const double k = e_b * area / (2.0 * r), omega = std::sqrt(k / (0.5 * m));
  const double v_crit = s_c * area / ((1.0 + e) * std::sqrt(0.5 * k * m));
  CHECK(v_crit == Approx(0.4618).epsilon(1e-3));
  const auto pair = [&](double v) {
    auto doc =
        test::bonded_scenario({sphere(Vec3::Zero(), r), sphere(Vec3(0, 0, 2.0 * r), r)}, 1.0001,
                              {{"youngs_modulus", e_b},
                               {"breakage", true},
                               {"compressive_strength", s_c},
                               {"compressive_cov", 0.0},
                               {"tensile_strength", 1e12},
                               {"tensile_cov", 0.0},
                               {"shear_strength", 1e12},
                               {"shear_cov", 0.0}});
    doc["interactions"][1]["restitution"] = e;
    doc["interactions"][1]["friction"] = 0.0;
    // Up to the first compression peak (ωt = π/2 after the touch) and beyond it, but before the
    // lower sphere, pushed back by the bond, could touch the plate again (ωt ≈ 2.28 for e = 0.5).
    const double gap = 1e-5;
    doc["protocol"] = {{"type", "impact"},
                       {"plate_material", "plate"},
                       {"impact_velocity", v},
                       {"gap", gap},
                       {"max_time", gap / v + 2.0 / omega}};
    doc["stop"] = {{"end_time", 1.0}};
    doc["output"] = {{"vtk_frames", 0}};
    return run_impact(doc, "pair");
  };
  const auto below = pair(0.95 * v_crit);  // measured threshold: 0.98–1.00 v_crit
  CHECK(below["bonds_broken"] == 0);
  CHECK(below["status"] == "no_failure");
  const auto above = pair(1.05 * v_crit);
  CHECK(above["bonds_broken"] == 1);
  CHECK(above["bonds_broken_by_mode"]["compression"] == 1);
  CHECK(above["status"] == "failure");  // two fragments of half the mass each
  CHECK(above["fragments"]["count"] == 2);
}

TEST_CASE("Impact: bad protocol settings are errors naming the key", "[impact][input]") {
  auto doc = sphere_on_plate(1.0, 0.5);
  const auto error_of = [](const nlohmann::json& d) -> std::string {
    try {
      (void)load_scenario(d, ".", test::builtin_registry());
    } catch (const InputError& e) {
      return e.pointer() + ": " + e.rule();
    }
    return "";
  };
  auto both = doc;
  both["protocol"]["drop_height"] = 0.5;
  CHECK(error_of(both).rfind("/protocol:", 0) == 0);
  auto neither = doc;
  neither["protocol"].erase("impact_velocity");
  CHECK(error_of(neither).rfind("/protocol:", 0) == 0);
  auto drop = neither;
  drop["protocol"]["drop_height"] = 0.5;
  CHECK(error_of(drop).rfind("/protocol/drop_height:", 0) == 0);  // no gravity
  drop["gravity"] = {0, 0, -9.81};
  CHECK(error_of(drop).empty());
  auto low = drop;
  low["protocol"]["drop_height"] = 1e-5;  // below the gap
  CHECK(error_of(low).rfind("/protocol/drop_height:", 0) == 0);
  auto compression = doc;
  compression["protocol"]["type"] = "uniaxial";
  CHECK(error_of(compression).rfind("/protocol/impact_velocity:", 0) == 0);
  auto orientation = doc;
  orientation["protocol"]["orientation"] = "upside_down";
  CHECK(error_of(orientation).rfind("/protocol/orientation", 0) == 0);
  auto unknown_plate = doc;
  unknown_plate["protocol"]["plate_material"] = "granite";
  CHECK(error_of(unknown_plate).rfind("/protocol/plate_material:", 0) == 0);
  auto no_interaction = doc;
  no_interaction["interactions"].erase(1);  // grain–plate
  CHECK(error_of(no_interaction).rfind("/interactions:", 0) == 0);
}

TEST_CASE("Impact: a drop under gravity touches at sqrt(2 g h)", "[impact]") {
  auto doc = sphere_on_plate(1.0, 0.5);
  doc["protocol"].erase("impact_velocity");
  doc["protocol"]["drop_height"] = 0.05;
  doc["gravity"] = {0, 0, -9.81};
  const auto s = run_impact(doc, "drop");
  CHECK(s["impact_velocity_m_per_s"].get<double>() == Approx(std::sqrt(2.0 * 9.81 * 0.05)));
  CHECK(s["drop_height_m"] == 0.05);
  // The rebound speed measured at the end includes the deceleration by gravity since the
  // contact (at most separation_time + a sample: 21 µs × 9.81 m/s², 2e-4 m/s).
  CHECK(s["restitution_largest_fragment"].get<double>() == Approx(0.5).epsilon(0.02));
}

TEST_CASE("Impact chain: the largest fragment goes again, the rest stays whole as debris",
          "[impact]") {
  const auto fixtures = std::filesystem::path(PELLETDEM_SOURCE_DIR) / "tests/fixtures/impact";
  auto doc = read_json_file(fixtures / "impact_block.json");
  doc["protocol"]["impacts"] = 3;
  doc["protocol"]["max_time"] = 1e-3;
  doc["output"]["vtk_frames"] = 0;
  const auto s = run_impact(doc, "chain");
  const auto& chain = s["impacts"];
  REQUIRE(chain.size() == 3);
  const double pellet = s["pellet_mass_kg"].get<double>();
  CHECK(chain[0]["launched_mass_kg"].get<double>() == Approx(pellet).epsilon(1e-12));
  CHECK(chain[0]["bonds_broken"].get<int>() > 0);  // the first impact breaks the block
  for (std::size_t k = 1; k < chain.size(); ++k) {
    INFO("impact " << k);
    // What goes again is the largest piece the impact before left.
    CHECK(chain[k]["launched_mass_kg"].get<double>() ==
          Approx(chain[k - 1]["launched_mass_kg"].get<double>() *
                 chain[k - 1]["largest_fragment_of_launched_mass"].get<double>())
              .epsilon(1e-12));
    CHECK(chain[k]["first_contact_time_s"].get<double>() >
          chain[k - 1]["first_contact_time_s"].get<double>() +
              chain[k - 1]["contact_duration_s"].get<double>());
    CHECK(chain[k]["impact_energy_J"].get<double>() <
          chain[k - 1]["impact_energy_J"].get<double>() * (1.0 + 1e-12));
  }
  // Every sphere is in the end-state fragments, the debris whole: the breaks of the chain are
  // the only damage.
  const auto& f = s["fragments"];
  CHECK(f["damage_fraction"].get<double>() ==
        Approx(s["bonds_broken"].get<double>() / s["bonds_initial"].get<double>()));
  int broken = 0;
  for (const auto& r : chain) broken += r["bonds_broken"].get<int>();
  CHECK(broken == s["bonds_broken"].get<int>());
}

TEST_CASE("Removed debris keeps its bonds for the fragment analysis, not as breaks",
          "[impact][fragments]") {
  // A straight chain of four bonded spheres; the last two are removed as debris.
  const double r = 0.2e-3;
  nlohmann::json spheres = nlohmann::json::array();
  for (int k = 0; k < 4; ++k) spheres.push_back(sphere(Vec3(2.0 * r * k, 0, 0), r));
  auto sim = test::build(test::bonded_scenario(spheres));
  REQUIRE(sim->bonds_initial() == 3);
  CHECK(sim->remove_particles({2, 3}) == 2);
  CHECK(sim->remove_particles({3}) == 0);  // already removed
  CHECK(sim->bonds_removed() == 2);
  CHECK(sim->bonds_intact() == 1);
  CHECK(sim->breaks.empty());
  const FragmentAnalysis a = analyze_fragments(fragment_input(*sim), 3.15e-3);
  CHECK(a.fragments.size() == 1);  // still one piece: removal is not breakage
  CHECK(a.damage_fraction == 0.0);
  CHECK_THROWS_AS(sim->remove_particles({4}), std::out_of_range);
}

TEST_CASE("Impact chain: when every piece is below the sieve nothing goes again", "[impact]") {
  // The 1.2 × 1.2 × 2.4 mm block is below the 3.15 mm sieve whole: with relaunch above_sieve
  // the chain ends after the first impact.
  const auto fixtures = std::filesystem::path(PELLETDEM_SOURCE_DIR) / "tests/fixtures/impact";
  auto doc = read_json_file(fixtures / "impact_block.json");
  doc["protocol"]["impacts"] = 3;
  doc["protocol"]["relaunch"] = "above_sieve";
  doc["output"]["vtk_frames"] = 0;
  const auto s = run_impact(doc, "nothing_left");
  CHECK(s["stop_reason"] == "nothing_to_relaunch");
  CHECK(s["impacts"].size() == 1);
  CHECK(std::isfinite(s["kinetic_energy_end_to_impact"].get<double>()));
}
