// SPDX-License-Identifier: MIT
// stress_strain.png/.svg (stress_strain_plot.hpp) checked on the gnuplot script it saves: the
// peak label stays inside the axes, the modulus fit is marked by its shaded window, the strain
// axis is monotone, the experiment is drawn; and --experiment files (experiment_overlay.hpp).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <pelletdem/error.hpp>
#include <pelletdem/experiment_overlay.hpp>
#include <pelletdem/stress_strain_plot.hpp>
#include <sstream>

#include "test_support.hpp"

using namespace pelletdem;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = test::scratch_dir("pelletdem_plot_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A curve.csv (linear to the peak at strain 0.01, then falling) whose strain steps back after a
/// break (k = 120), as the overlap correction can.
std::vector<CurvePoint> write_curve(const fs::path& file) {
  std::ofstream c(file);
  c << "time_s,plate_gap_m,force_top_N,force_bottom_N,force_N,length_m,strain,stress_Pa\n";
  std::vector<CurvePoint> points;
  for (int k = 0; k <= 200; ++k) {
    const double strain = 1e-4 * k - (k == 120 ? 1.5e-3 : 0.0);
    const double stress = 1e5 * (k <= 100 ? k : 200 - k);
    c << k << ",0,0,0,0,0," << strain << ',' << stress << '\n';
    points.push_back({strain, stress});
  }
  return points;
}

}  // namespace

TEST_CASE("The stress-strain figure: label inside, fit window marked, monotone strain, overlay",
          "[plot]") {
  const fs::path dir = scratch("figure");
  const auto analysis = analyze_curve(write_curve(dir / "curve.csv"));
  REQUIRE(analysis.youngs_modulus == Approx(1e9));  // 10 MPa at strain 0.01
  ExperimentOverlay table4;
  table4.label = "experiment TMW";
  table4.stress = Target{16.62e6, 6.35e6};
  table4.strain = Target{0.06, 0.01};
  table4.modulus = Target{324e6, 86e6};
  StressStrainFigure f{
      dir / "curve.csv", dir / "s.png", dir / "s.svg", dir / "s.gp", "test", 0.010, &table4};
  REQUIRE(plot_stress_strain(f, analysis));  // gnuplot is a project dependency
  CHECK(fs::file_size(dir / "s.png") > 1000);
  CHECK(fs::file_size(dir / "s.svg") > 1000);
  const std::string gp = read_text(dir / "s.gp");
  // The peak label goes on the side of its point with more room, so it cannot leave the axes:
  // right-justified (ending left of the point) in the right half, left-justified in the left.
  CHECK(gp.find("PEAKLABEL = sprintf('peak %.2f MPa at strain %.4f', 10, 0.01)") !=
        std::string::npos);
  CHECK(gp.find("if (0.01 > 0.5*XMAX) {") != std::string::npos);
  CHECK(gp.find("set label 1 PEAKLABEL at 0.01, 10 right point pt 7") != std::string::npos);
  CHECK(gp.find("set label 1 PEAKLABEL at 0.01, 10 left point pt 7") != std::string::npos);
  // The modulus fit: its window shaded, its line extended past the window.
  CHECK(gp.find("set object 2 rect from ") != std::string::npos);
  CHECK(gp.find("E=1000;") != std::string::npos);
  CHECK(gp.find("title sprintf('E = %.0f MPa (fit window shaded)', E)") != std::string::npos);
  // The strain axis is the running maximum (reset at the first point, so replot works).
  CHECK(gp.find("using (m = ($0 == 0 || $7 > m) ? $7 : m):($8/1e6)") != std::string::npos);
  // The experiment: the σ_f × ε_f box at mean ± σ, the E slopes, the axes past the box.
  CHECK(gp.find("set object 3 rect from 0.05, 10.27 to 0.07, 22.97") != std::string::npos);
  CHECK(gp.find("324*x") != std::string::npos);
  CHECK(gp.find("XMAX = XMAX > 0.07") != std::string::npos);
  // The legend sits below the axes, never on the data; the SVG is the same plot again.
  CHECK(gp.find("set key outside below") != std::string::npos);
  CHECK(gp.find("set terminal svg") != std::string::npos);
  CHECK(gp.find("replot") != std::string::npos);
}

TEST_CASE("A measured curve as the experiment is drawn as its own line", "[plot]") {
  const fs::path dir = scratch("measured");
  const auto analysis = analyze_curve(write_curve(dir / "curve.csv"));
  {
    std::ofstream m(dir / "measured.csv");
    m << "displacement_m,force_N\n";
    for (int k = 0; k <= 10; ++k) m << 2e-5 * k << ',' << 30.0 * k << '\n';
  }
  const SpecimenGeometry g{false, 6e-3, 20e-3};
  const ExperimentOverlay e = read_experiment(dir / "measured.csv", "", "uniaxial", g);
  REQUIRE(e.curve.size() == 11);
  // Eq. 1–2: ε = u/l0, σ = F/(π r²).
  CHECK(e.curve[10].strain == Approx(2e-4 / 20e-3));
  CHECK(e.curve[10].stress == Approx(300.0 / (3.14159265358979 * 9e-6)));
  StressStrainFigure f{dir / "curve.csv", dir / "s.png", {}, dir / "s.gp", "test", 0.010, &e};
  REQUIRE(plot_stress_strain(f, analysis));
  const std::string gp = read_text(dir / "s.gp");
  CHECK(gp.find("$EXPERIMENT << EOD") != std::string::npos);
  CHECK(gp.find("$EXPERIMENT using 1:($2/1e6) with lines") != std::string::npos);
  CHECK(gp.find("set terminal svg") == std::string::npos);  // no SVG asked
}

TEST_CASE("Experiment files: Table 4 entries chosen by code, bad files named", "[plot]") {
  const fs::path dir = scratch("files");
  const SpecimenGeometry g{true, 6e-3, 20e-3};
  const fs::path tables = fs::path(PELLETDEM_SOURCE_DIR) / "data" / "paper_tables.json";
  const ExperimentOverlay tmw = read_experiment(tables, "TMW", "diametrical", g);
  REQUIRE(tmw.stress.has_value());
  CHECK(tmw.stress->mean == Approx(15.40e6));
  CHECK(tmw.stress->sd == Approx(4.40e6));
  CHECK(tmw.label == "experiment TMW");
  const auto pointer_of = [&](const fs::path& file, const std::string& pellet) {
    try {
      read_experiment(file, pellet, "diametrical", g);
    } catch (const InputError& e) {
      return e.pointer();
    }
    return std::string("no error");
  };
  CHECK(pointer_of(tables, "") == "--experiment-pellet");      // several pellets: which one?
  CHECK(pointer_of(tables, "NOPE") == "--experiment-pellet");  // no such code
  {
    std::ofstream bad(dir / "bad.json");
    bad << R"({"code": "X", "diametrical": {"stress_MPa": [15.4]}})";
  }
  CHECK(pointer_of(dir / "bad.json", "") == "--experiment: /diametrical/stress_MPa");
  {
    std::ofstream other(dir / "other.json");
    other << R"({"code": "X", "uniaxial": {"stress_MPa": [15.4, 2]}})";
  }
  CHECK(pointer_of(dir / "other.json", "") == "--experiment");  // no diametrical KPIs
  CHECK(pointer_of(dir / "curve.txt", "") == "--experiment");   // neither .csv nor .json
}
