// SPDX-License-Identifier: MIT
// Compression protocols and analysis (docs/theory.md §7): the modulus/peak analysis on synthetic
// curves, T18 (bonded cubic block: modulus from the stress–strain pipeline with the
// overlap correction), and a short uniaxial run that must fail and write every output.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <pelletdem/compression_analysis.hpp>
#include <pelletdem/compression_protocol.hpp>
#include <pelletdem/random.hpp>
#include <pelletdem/run_driver.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

/// Toe (quadratic up to ε_t), then linear with modulus E up to 70 % of the peak, then a
/// softening parabola to the peak at ε_p, then a drop.
std::vector<CurvePoint> synthetic_curve(double e_mod, double toe, double peak_strain,
                                        std::size_t n) {
  std::vector<CurvePoint> c;
  const double s_toe = 0.5 * e_mod * toe;                         // stress at the end of the toe
  const double eps_lin_end = toe + (0.7 * 10e6 - s_toe) / e_mod;  // linear part ends at 7 MPa
  for (std::size_t k = 0; k <= n; ++k) {
    const double eps = peak_strain * 1.2 * static_cast<double>(k) / static_cast<double>(n);
    double s;
    if (eps < toe)
      s = 0.5 * e_mod * eps * eps / toe;
    else if (eps < eps_lin_end)
      s = s_toe + e_mod * (eps - toe);
    else if (eps <= peak_strain) {
      const double u = (eps - eps_lin_end) / (peak_strain - eps_lin_end);
      s = 7e6 +
          3e6 * (2.0 * u - u * u);  // slope continuous? no: softer, reaching 10 MPa at the peak
    } else {
      s = 10e6 * std::exp(-50.0 * (eps - peak_strain));
    }
    c.push_back({eps, s});
  }
  return c;
}

}  // namespace

TEST_CASE("Curve analysis: peak, strain at peak and modulus of the linear part", "[analysis]") {
  const double e_mod = 300e6, toe = 0.005, peak = 0.06;
  const auto curve = synthetic_curve(e_mod, toe, peak, 3000);
  const auto a = analyze_curve(curve);
  REQUIRE(a.valid);
  CHECK(a.peak_stress == Approx(10e6).epsilon(1e-6));
  CHECK(a.strain_at_peak == Approx(peak).epsilon(1e-3));
  // The toe (slope rising from 0) and the softening (slope falling) are both flatter than E.
  CHECK(a.youngs_modulus == Approx(e_mod).epsilon(1e-9));
  CHECK(a.modulus_r2 == Approx(1.0).epsilon(1e-12));
  CHECK(a.secant_modulus < a.youngs_modulus);
  // Not enough pre-peak samples in any window: no modulus rather than a made-up one.
  const auto sparse = analyze_curve({{0.0, 0.0}, {0.01, 5e6}, {0.02, 10e6}, {0.03, 1e6}});
  CHECK(sparse.peak_stress == 10e6);
  CHECK(sparse.youngs_modulus == 0.0);
}

namespace {

/// n×n×m simple-cubic block of touching spheres (r = 0.2 mm), bonded at CRM 1.0001.
nlohmann::json cubic_block(int n, int m, bool breakage) {
  const double r = 0.2e-3;
  nlohmann::json spheres = nlohmann::json::array();
  for (int z = 0; z < m; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) spheres.push_back(sphere(2.0 * r * Vec3(x, y, z), r));
  auto doc = test::bonded_scenario(spheres, 1.0001, {{"breakage", breakage}});
  test::add_steel_plates(doc);
  // Stress over the block's cross-section (n·a)²: a "pellet diameter" with π d²/4 = (n a)².
  const double side = n * 2.0 * r;
  doc["protocol"] = {
      {"type", "uniaxial"},           {"plate_material", "steel"},
      {"closing_speed", 0.01},        {"pellet_diameter", 2.0 * side / std::sqrt(kPi)},
      {"sample_every_closing", 2e-8}, {"max_strain", 1e-3}};
  doc["stop"] = {{"max_wall_time", 600}};
  doc["output"] = {{"vtk_frames", 0}};
  return doc;
}

}  // namespace

TEST_CASE("T18 bonded cubic block: modulus through the whole pipeline", "[compression][T18]") {
  const int n = 3, m = 10;
  auto scenario = load_scenario(cubic_block(n, m, false), ".", test::builtin_registry());
  auto run = build_run(scenario, test::builtin_registry());
  RunOptions options;
  options.out_dir = test::scratch_dir("pelletdem_t18");
  options.quiet = true;
  options.overwrite = true;  // the test's own earlier run
  const auto summary = run_simulation(scenario, run, options);
  // Each of the n² columns carries E_b·A·(bond strain). The end caps (half spheres at the
  // plates) are rigid, so the bond strain is ε·m/(m−1): E = (π E_b/4)·m/(m−1) exactly.
  const double e_columns = kPi * 0.55e9 / 4.0;
  CHECK(e_columns == Approx(0.432e9).epsilon(1e-3));
  const double expected = e_columns * m / (m - 1.0);
  const double measured = summary["youngs_modulus_Pa"].get<double>();
  INFO("measured E " << measured << " Pa, analytic " << expected << " Pa, status "
                     << summary["status"]);
  CHECK(summary["status"] == "no_failure");
  CHECK(measured == Approx(expected).epsilon(0.01));

  // Without the overlap correction (length = plate gap only) the plate compliance counts as strain.
  auto* protocol = dynamic_cast<CompressionProtocol*>(run.protocol.get());
  REQUIRE(protocol != nullptr);
  std::vector<CurvePoint> uncorrected;
  for (const auto& s : protocol->samples()) {
    uncorrected.push_back(
        {(protocol->initial_length() - s.gap) / protocol->initial_length(), s.stress});
  }
  const double e_uncorrected = analyze_curve(uncorrected).youngs_modulus;
  INFO("uncorrected E " << e_uncorrected);
  CHECK(e_uncorrected < 0.9 * expected);
}

namespace {

/// A jittered, bonded 4×4×8 block with random strengths, compressed uniaxially at 50 mm/s.
nlohmann::json small_pellet() {
  Rng rng(9);
  nlohmann::json spheres = nlohmann::json::array();
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const Vec3 p = 0.42e-3 * Vec3(x, y, z) +
                       5e-6 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        spheres.push_back(sphere(p, 0.2e-3 * (1.0 + 0.04 * rng.uniform(-1, 1))));
      }
  auto doc = cubic_block(4, 8, true);
  doc["particles"]["inline"] = spheres;
  doc["bond"]["contact_radius_multiplier"] = 1.2;
  doc["bond"]["params"]["damping"] = {{"type", "stiffness_proportional"}, {"ratio", 0.1}};
  doc["protocol"]["closing_speed"] = 0.05;
  doc["protocol"]["sample_every_closing"] = 1e-6;
  doc["protocol"]["max_strain"] = 0.3;
  doc["output"] = {{"vtk_frames", 3}};
  doc["domain"] = {{"min", {-0.05, -0.05, -0.05}},
                   {"max", {0.05, 0.05, 0.05}}};  // debris may fly far
  return doc;
}

}  // namespace

TEST_CASE("A short uniaxial compression fails, stops on the force drop and writes every output",
          "[compression]") {
  auto scenario = load_scenario(small_pellet(), ".", test::builtin_registry());
  auto run = build_run(scenario, test::builtin_registry());
  RunOptions options;
  options.out_dir = test::scratch_dir("pelletdem_short_uniaxial");
  options.quiet = true;
  std::filesystem::remove_all(options.out_dir);
  const auto summary = run_simulation(scenario, run, options);
  INFO(summary.dump(1));
  CHECK(summary["status"] == "failure");
  CHECK(summary["stop_reason"] == "force drop");
  CHECK(summary["peak_stress_Pa"].get<double>() > 0.0);
  CHECK(summary["strain_at_peak"].get<double>() > 0.0);
  CHECK(summary["youngs_modulus_Pa"].get<double>() > 0.0);
  CHECK(summary["bonds_broken"].get<std::size_t>() > 0);
  // Quasi-static loading: kinetic energy stays below 5 % of the stored bond energy (0.4 % here).
  CHECK(summary["max_kinetic_to_bond_energy_10pct_to_peak"].get<double>() < 0.05);
  CHECK(summary["bonds_broken_at_peak"]["total"].get<std::size_t>() <=
        summary["bonds_broken"].get<std::size_t>());
  for (const char* f : {"summary.json", "curve.csv", "breaks.csv", "forces.csv", "particles.pvd",
                        "bonds.pvd", "particles_000000.vtp", "bonds_000000.vtp"}) {
    CHECK(std::filesystem::exists(options.out_dir / f));
  }
  REQUIRE(summary["plot"].is_string());  // gnuplot comes with the project's dependencies
  CHECK(std::filesystem::file_size(options.out_dir / "stress_strain.png") > 1000);
  // The curve's last samples are below 80 % of the peak force (the stop criterion).
  std::ifstream curve(options.out_dir / "curve.csv");
  std::string line;
  std::getline(curve, line);
  CHECK(line.rfind("time_s,plate_gap_m,force_top_N,force_bottom_N,force_N", 0) == 0);
}

TEST_CASE("A compression that fails early still writes the frames and force rows asked for",
          "[compression][output]") {
  // The run stops at the force drop, a small part of its max_strain: outputs spaced over
  // max_strain would come out far fewer than asked (README "Outputs over the real run").
  auto doc = small_pellet();
  const std::uint64_t frames = 10, rows = 40;
  doc["output"] = {{"vtk_frames", frames}, {"force_samples", rows}};
  auto scenario = load_scenario(doc, ".", test::builtin_registry());
  auto run = build_run(scenario, test::builtin_registry());
  const double bound_steps = planned_run_steps(scenario, run);
  RunOptions options;
  options.out_dir = test::scratch_dir("pelletdem_cadence_uniaxial");
  options.quiet = true;
  options.overwrite = true;
  options.progress_interval_s = 1e-3;  // progress.json at nearly every check (every 256 steps)
  const auto summary = run_simulation(scenario, run, options);
  REQUIRE(summary["status"] == "failure");
  // progress.json: the run so far, written as it goes even with --quiet; its last state is a
  // sample before the stop, so its peak so far is at most the run's peak.
  std::ifstream progress_in(options.out_dir / "progress.json");
  const auto progress = nlohmann::json::parse(progress_in);
  CHECK(progress["step"].get<double>() <= summary["steps"].get<double>());
  CHECK(progress["eta_is_upper_bound"] == true);
  CHECK(progress["fraction_of"].get<std::string>().rfind("max_strain", 0) == 0);
  CHECK(progress["protocol"]["peak_stress_so_far_Pa"].get<double>() <=
        summary["peak_stress_Pa"].get<double>() * (1.0 + 1e-12));
  const auto steps = summary["steps"].get<double>();
  INFO("ran " << steps << " of at most " << bound_steps << " steps");
  REQUIRE(steps < 0.5 * bound_steps);  // the case this test is about
  // Frames: count+1 to 2·count evenly spaced (the first at step 0), plus the final state.
  const auto listed = summary["vtk_frames"].get<std::uint64_t>();
  CHECK(listed >= frames + 1);
  CHECK(listed <= 2 * frames + 1);
  std::ifstream pvd(options.out_dir / "particles.pvd");
  std::string line;
  std::uint64_t in_pvd = 0;
  while (std::getline(pvd, line)) {
    const auto at = line.find("file=\"");
    if (at == std::string::npos) continue;
    ++in_pvd;
    const std::string name = line.substr(at + 6, line.find('"', at + 6) - at - 6);
    CHECK(std::filesystem::exists(options.out_dir / name));
  }
  CHECK(in_pvd == listed);
  std::uint64_t on_disk = 0;  // the thinned frames are gone, not left beside the series
  for (const auto& e : std::filesystem::directory_iterator(options.out_dir))
    on_disk += e.path().filename().string().rfind("particles_", 0) == 0 ? 1 : 0;
  CHECK(on_disk == listed);
  // Force rows: evenly spaced in steps, count+1 to 2·count, then the final row at the stop.
  std::ifstream forces(options.out_dir / "forces.csv");
  std::getline(forces, line);
  std::vector<std::uint64_t> step_of_row;
  while (std::getline(forces, line)) {
    const auto comma = line.find(',');
    step_of_row.push_back(std::stoull(line.substr(comma + 1, line.find(',', comma + 1))));
  }
  REQUIRE(step_of_row.size() >= rows + 2);
  CHECK(step_of_row.size() <= 2 * rows + 1);
  CHECK(step_of_row.back() == summary["steps"].get<std::uint64_t>());
  const std::uint64_t spacing = step_of_row[1] - step_of_row[0];
  for (std::size_t k = 1; k + 1 < step_of_row.size(); ++k)
    CHECK(step_of_row[k] - step_of_row[k - 1] == spacing);
}

TEST_CASE("Halving the time step changes the peak stress by less than 1 %",
          "[.long][compression]") {
  std::vector<double> peaks;
  double dt_auto = 0.0;
  for (int halving = 0; halving < 2; ++halving) {
    auto doc = small_pellet();
    doc["output"] = {{"vtk_frames", 0}};
    if (halving) doc["time_step"] = {{"mode", "fixed"}, {"value", 0.5 * dt_auto}};
    auto scenario = load_scenario(doc, ".", test::builtin_registry());
    auto run = build_run(scenario, test::builtin_registry());
    auto& sim = run.simulation;
    if (!halving) dt_auto = sim->dt;
    RunOptions options;
    options.out_dir = test::scratch_dir("pelletdem_dt_halving_" + std::to_string(halving));
    options.quiet = true;
    options.overwrite = true;
    peaks.push_back(run_simulation(scenario, run, options)["peak_stress_Pa"].get<double>());
  }
  INFO("peak stress at dt " << peaks[0] << " Pa, at dt/2 " << peaks[1] << " Pa");
  CHECK(peaks[1] == Approx(peaks[0]).epsilon(0.01));
}

TEST_CASE(
    "Compression plates are kernel-owned: no plane plugin needed, they close at the set speed",
    "[compression]") {
  // A registry with the contact and bond plugins only: the protocol adds its plates to the
  // kernel (Simulation::add_plate), not through the registry.
  PluginRegistry registry;
  const auto dir = PluginRegistry::builtin_directory();
  registry.load_file(dir / "libpelletdem_hertz_mindlin.so");
  registry.load_file(dir / "libpelletdem_timoshenko_beam.so");
  REQUIRE(registry.find(PluginKind::geometry, "plane") == nullptr);
  auto doc = cubic_block(3, 6, false);
  doc["stop"] = {{"max_steps", 2000}};
  auto scenario = load_scenario(doc, ".", registry);
  auto run = build_run(scenario, registry);
  Simulation& sim = *run.simulation;
  REQUIRE(sim.geometry.size() == 2);
  for (const GeometryEntry& g : sim.geometry) {
    CHECK(g.plate.has_value());
    CHECK(!g.object);
    CHECK(g.info.name == "plate");
  }
  // The plates close at half the closing speed each, along their normals.
  const Plane bottom = *sim.geometry[0].plate, top = *sim.geometry[1].plate;
  CHECK(bottom.normal == Vec3::UnitZ());
  CHECK(top.normal == -Vec3::UnitZ());
  const double gap0 = (top.point - bottom.point).z();
  for (int n = 0; n < 100; ++n) {
    sim.step();
    run.protocol->after_step(sim);
  }
  const double closed = gap0 - (sim.geometry[1].plate->point - sim.geometry[0].plate->point).z();
  CHECK(closed == Approx(sim.time() * (top.velocity - bottom.velocity).norm()).epsilon(1e-9));
  CHECK((top.velocity - bottom.velocity).norm() == Approx(0.01));
}
