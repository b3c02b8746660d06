// SPDX-License-Identifier: MIT
// Outputs never harm the user's files: safe names, no deleting what a run did not write,
// escaped CSV headers and gnuplot strings.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <pelletdem/compression_protocol.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/output_directory.hpp>
#include <pelletdem/packing_spec.hpp>
#include <pelletdem/run_driver.hpp>
#include <pelletdem/safe_text.hpp>
#include <pelletdem/stress_strain_plot.hpp>
#include <sstream>

#include "test_support.hpp"

using namespace pelletdem;
namespace fs = std::filesystem;
using pelletdem::test::input_error_pointer;

namespace {

/// A fresh, empty scratch directory for one test.
fs::path scratch(const std::string& tag) {
  const fs::path dir =
      fs::temp_directory_path() / ("pelletdem_safety_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("Unsafe scenario names are refused at /name", "[safety][names]") {
  const std::vector<std::string> bad = {"../../x",     "..",
                                        ".",           "/tmp/abs",
                                        "a/b",         ".hidden",
                                        "-rf",         "a b",
                                        "line\nbreak", "tab\there",
                                        "x\x01y",      "quote'name",
                                        "semi;colon",  std::string(101, 'n'),
                                        "back\\slash", "star*"};
  for (const auto& name : bad) {
    INFO("name: " << name);
    CHECK_FALSE(unsafe_name_reason(name).empty());
    auto doc = test::minimal_scenario();
    doc["name"] = name;
    CHECK(input_error_pointer([&] { load_scenario(doc, ".", test::builtin_registry()); }) ==
          "/name");
  }
  for (const std::string& good : std::vector<std::string>{"tmw_961_uniaxial_crm1.2", "a", "run+1=x",
                                                          "A-b.c_d", std::string(100, 'n')}) {
    INFO("name: " << good);
    CHECK(unsafe_name_reason(good).empty());
    auto doc = test::minimal_scenario();
    doc["name"] = good;
    CHECK_NOTHROW(load_scenario(doc, ".", test::builtin_registry()));
  }
}

TEST_CASE("Unsafe packing names are refused at /name", "[safety][names]") {
  const fs::path dir = scratch("packing_name");
  const fs::path spec = dir / "spec.json";
  write_text(spec, R"({"name": "../../escape", "generator": {"model": "lattice",
      "params": {"counts": [2, 2, 2], "radius": 1e-3, "spacing": 2.5e-3}}})");
  CHECK(input_error_pointer([&] { load_packing_spec(spec, test::builtin_registry()); }) == "/name");
}

TEST_CASE("An output directory holding files no run wrote is refused, and left as it was",
          "[safety][cleanup]") {
  // The user's own files carry the names a run writes and names it does not.
  for (const std::string user_file : {"curve.csv", "summary.json", "notes.txt"}) {
    INFO("user file: " << user_file);
    const fs::path dir = scratch("user_files");
    write_text(dir / user_file, "the user's data\n");
    for (bool overwrite : {false, true}) {
      CHECK(input_error_pointer([&] { OutputDirectory out(dir, overwrite); }) == "--out");
      CHECK(read_text(dir / user_file) == "the user's data\n");
      CHECK_FALSE(fs::exists(dir / kRunManifestName));
    }
  }
  // A subdirectory counts as something no run wrote.
  const fs::path dir = scratch("subdir");
  fs::create_directories(dir / "keep");
  CHECK(input_error_pointer([&] { OutputDirectory out(dir, true); }) == "--out");
  CHECK(fs::is_directory(dir / "keep"));
  // A path that is a file is refused.
  write_text(dir / "plain", "x");
  CHECK(input_error_pointer([&] { OutputDirectory out(dir / "plain", true); }) == "--out");
  CHECK(read_text(dir / "plain") == "x");
}

TEST_CASE("An earlier run is replaced only with overwrite, and only the files it wrote",
          "[safety][cleanup]") {
  const fs::path dir = scratch("earlier_run") / "new" / "nested";
  {
    OutputDirectory first(dir, false);  // created, with its parents
    write_text(first.file("curve.csv"), "old curve\n");
    write_text(first.file("summary.json"), "{}\n");
  }
  CHECK(input_error_pointer([&] { OutputDirectory again(dir, false); }) == "--out");
  CHECK(read_text(dir / "curve.csv") == "old curve\n");

  // A file the earlier run did not list blocks the overwrite, and nothing is removed.
  write_text(dir / "mine.txt", "keep\n");
  CHECK(input_error_pointer([&] { OutputDirectory again(dir, true); }) == "--out");
  CHECK(read_text(dir / "curve.csv") == "old curve\n");
  CHECK(read_text(dir / "mine.txt") == "keep\n");
  fs::remove(dir / "mine.txt");

  // A tampered manifest cannot point outside the directory.
  const fs::path outside = dir.parent_path() / "outside.txt";
  write_text(outside, "outside\n");
  { std::ofstream(dir / kRunManifestName, std::ios::app) << "../outside.txt\n/etc/passwd\n"; }
  {
    OutputDirectory replaced(dir, true);
    CHECK_FALSE(fs::exists(dir / "curve.csv"));
    CHECK_FALSE(fs::exists(dir / "summary.json"));
    write_text(replaced.file("forces.csv"), "new\n");
  }
  CHECK(read_text(outside) == "outside\n");
  CHECK(read_text(dir / "forces.csv") == "new\n");
  CHECK(read_text(dir / kRunManifestName).find("curve.csv") == std::string::npos);
}

TEST_CASE("A run refuses a directory with the user's files before writing anything",
          "[safety][cleanup]") {
  const fs::path dir = scratch("run_refused");
  write_text(dir / "breaks.csv", "user breaks\n");
  auto doc = test::minimal_scenario();
  const auto scenario = load_scenario(doc, ".", test::builtin_registry());
  auto run = build_run(scenario, test::builtin_registry());
  RunOptions options;
  options.out_dir = dir;
  options.quiet = true;
  options.overwrite = true;
  CHECK_THROWS_AS(run_simulation(scenario, run, options), InputError);
  CHECK(read_text(dir / "breaks.csv") == "user breaks\n");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);

  // Into a new directory the run writes its outputs, its manifest and the resolved scenario,
  // which validates and names what it ran.
  const fs::path fresh = dir / "fresh";
  options.out_dir = fresh;
  options.overwrite = false;
  auto run_sim2 = build_run(scenario, test::builtin_registry());
  run_simulation(scenario, run_sim2, options);
  for (const char* f : {"summary.json", "forces.csv", "scenario.json", kRunManifestName})
    CHECK(fs::exists(fresh / f));
  const auto copy = nlohmann::json::parse(read_text(fresh / "scenario.json"));
  CHECK(copy == scenario.document);
  // Every file in the directory is one the run listed.
  const std::string manifest = read_text(fresh / kRunManifestName);
  for (const auto& e : fs::directory_iterator(fresh)) {
    const std::string name = e.path().filename().string();
    if (name != kRunManifestName) CHECK(manifest.find(name + "\n") != std::string::npos);
  }
}

TEST_CASE("CSV fields are quoted and gnuplot strings escaped", "[safety][escaping]") {
  CHECK(csv_field("plate_top") == "plate_top");
  CHECK(csv_field("fl,o\"or") == "\"fl,o\"\"or\"");
  CHECK(csv_field("two\nlines") == "\"two\nlines\"");
  std::string lit;
  REQUIRE(gnuplot_single_quoted("it's", lit));
  CHECK(lit == "'it''s'");
  CHECK_FALSE(gnuplot_single_quoted("new\nline", lit));
  CHECK(lit == "'it''s'");

  // A geometry named fl,o"or: the header still has exactly 2 + 8 columns, each whole.
  auto doc = test::minimal_scenario();
  doc["geometry"] =
      nlohmann::json::array({{{"name", "fl,o\"or"},
                              {"model", "plane"},
                              {"material", "plate"},
                              {"params", {{"point", {0, 0, -2e-3}}, {"normal", {0, 0, 1}}}}}});
  const auto scenario = load_scenario(doc, ".", test::builtin_registry());
  auto run = build_run(scenario, test::builtin_registry());
  RunOptions options;
  options.out_dir = scratch("csv_header");
  options.quiet = true;
  run_simulation(scenario, run, options);
  std::ifstream forces(options.out_dir / "forces.csv");
  std::string header;
  std::getline(forces, header);
  CHECK(header.rfind("time_s,step,\"fl,o\"\"or_fx_N\",\"fl,o\"\"or_fy_N\",", 0) == 0);
  // Count RFC 4180 fields.
  int fields = 1;
  bool quoted = false;
  for (char c : header) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) ++fields;
  }
  CHECK(fields == 10);
}

TEST_CASE("The stress-strain plot is drawn into a path with an apostrophe", "[safety][escaping]") {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    WARN("gnuplot not installed; plot path escaping not exercised");
    return;
  }
  const fs::path dir = scratch("apostrophe") / "it's here";
  fs::create_directories(dir);
  const fs::path curve = dir / "curve.csv";
  {
    std::ofstream c(curve);
    c << "time_s,plate_gap_m,force_top_N,force_bottom_N,force_N,length_m,strain,stress_Pa\n";
    for (int k = 0; k <= 20; ++k)
      c << k << ",0,0,0,0,0," << 0.001 * k << ',' << 1e6 * (k <= 10 ? k : 20 - k) << '\n';
  }
  std::vector<CurvePoint> points;
  for (int k = 0; k <= 20; ++k) points.push_back({0.001 * k, 1e6 * (k <= 10 ? k : 20 - k)});
  const auto analysis = analyze_curve(points);
  StressStrainFigure figure{
      curve, dir / "plot.png", dir / "plot.svg", {}, "title with ' and \" quotes", 0.01, nullptr};
  CHECK(plot_stress_strain(figure, analysis));
  CHECK(fs::file_size(dir / "plot.png") > 1000);
  CHECK(fs::file_size(dir / "plot.svg") > 1000);
}

TEST_CASE("A manifest that is a link, a busy directory and unwritten names are handled safely",
          "[safety][cleanup]") {
  const fs::path root = scratch("links");
  // A symbolic link as manifest, to an existing file and to a missing one: refused, targets
  // untouched and not created.
  const fs::path victim = root / "victim.txt";
  write_text(victim, "precious\n");
  for (const fs::path& target : {victim, root / "not_there.txt"}) {
    const fs::path dir = root / ("out_" + target.stem().string());
    fs::create_directories(dir);
    fs::create_symlink(target, dir / kRunManifestName);
    for (bool overwrite : {false, true}) {
      CHECK(input_error_pointer([&] { OutputDirectory out(dir, overwrite); }) == "--out");
    }
  }
  CHECK(read_text(victim) == "precious\n");
  CHECK_FALSE(fs::exists(root / "not_there.txt"));
  // A hard-linked manifest (a snapshot copy) is not truncated in place.
  const fs::path hard = root / "hard";
  fs::create_directories(hard);
  write_text(victim, "# pelletdem run outputs v1\n");
  fs::create_hard_link(victim, hard / kRunManifestName);
  CHECK(input_error_pointer([&] { OutputDirectory out(hard, true); }) == "--out");
  CHECK(read_text(victim) == "# pelletdem run outputs v1\n");

  // Two runs into one directory at once: the second is refused.
  const fs::path busy = root / "busy";
  {
    OutputDirectory first(busy, false);
    CHECK(input_error_pointer([&] { OutputDirectory second(busy, true); }) == "--out");
  }
  // A name registered but never written leaves the manifest at the end of the run.
  {
    OutputDirectory out(busy, true);
    write_text(out.file("written.csv"), "x\n");
    out.file("stress_strain.png");  // e.g. gnuplot missing
    out.finalize();
  }
  const std::string manifest = read_text(busy / kRunManifestName);
  CHECK(manifest.find("written.csv\n") != std::string::npos);
  CHECK(manifest.find("stress_strain.png") == std::string::npos);
  // A listed file replaced by a link is removed as a link; its target survives.
  fs::remove(busy / "written.csv");
  fs::create_symlink(victim, busy / "written.csv");
  { OutputDirectory out(busy, true); }
  CHECK_FALSE(fs::exists(fs::symlink_status(busy / "written.csv")));
  CHECK(fs::exists(victim));
}

TEST_CASE("File names reach gnuplot as absolute paths, never as a pipe", "[safety][escaping]") {
  std::string lit;
  REQUIRE(gnuplot_file_literal("|tee /tmp/x", lit));
  CHECK(lit.rfind("'/", 0) == 0);
  CHECK(lit.find("/|tee /tmp/x'") != std::string::npos);
  REQUIRE(gnuplot_file_literal("<cat x", lit));
  CHECK(lit.rfind("'/", 0) == 0);
}
