// SPDX-License-Identifier: MIT
// Sweeps and calibration: the designs, the expansion of a sweep into validated runs, and the
// errors of bad sweep and calibration files (each naming its JSON pointer).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <pelletdem/calibration.hpp>
#include <pelletdem/design.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/safe_text.hpp>
#include <pelletdem/sweep.hpp>
#include <set>

#include "test_support.hpp"

using namespace pelletdem;
using Json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path kFixtures = fs::path(PELLETDEM_SOURCE_DIR) / "tests" / "fixtures" / "sweep";

/// Writes `doc` as a sweep or calibration file beside the fixtures' scenarios (a scratch copy
/// of them, so relative paths resolve) and returns its path.
fs::path write_beside_fixtures(const Json& doc, const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("pelletdem_sweep_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* f : {"small_pellet_uniaxial.json", "cubic_block_uniaxial.json"})
    fs::copy_file(kFixtures / f, dir / f, fs::copy_options::overwrite_existing);
  std::ofstream(dir / name) << doc.dump(2);
  return dir / name;
}

Json block_sweep() {
  return Json{{"name", "block"},
              {"base", "cubic_block_uniaxial.json"},
              {"parameters",
               {{{"name", "E_b"},
                 {"pointer", "/bond/params/youngs_modulus"},
                 {"min", 1e8},
                 {"max", 1e9},
                 {"scale", "log"}}}},
              {"design", {{"type", "list"}, {"values", {{2e8}, {4e8}}}}}};
}

/// A malformed input: an edit of a good document and the start of the one-line error.
struct BadFile {
  const char* what;
  std::function<void(Json&)> edit;
  const char* expected;
};

/// Applies each edit to `good`, loads the result with `load`, and checks the error line.
void check_bad_files(const Json& good, const std::vector<BadFile>& cases,
                     const std::function<void(const Json&)>& load) {
  for (const auto& c : cases) {
    Json doc = good;
    c.edit(doc);
    std::string error = "<no error>";
    try {
      load(doc);
    } catch (const InputError& e) {
      error = e.what();
    }
    INFO(c.what << ": " << error);
    CHECK(error.rfind(c.expected, 0) == 0);
  }
}

}  // namespace

TEST_CASE("Sobol' design: every 2^k prefix stratifies every coordinate", "[sweep][design]") {
  for (std::uint64_t seed : {1u, 7u}) {
    const auto p = sobol_design(64, kMaxSobolDimensions, seed);
    for (std::size_t n : {2u, 8u, 32u, 64u}) {
      for (int d = 0; d < kMaxSobolDimensions; ++d) {
        std::set<std::size_t> cells;
        for (std::size_t i = 0; i < n; ++i) {
          REQUIRE(p[i][d] >= 0.0);
          REQUIRE(p[i][d] < 1.0);
          cells.insert(static_cast<std::size_t>(p[i][d] * static_cast<double>(n)));
        }
        INFO("seed " << seed << ", n " << n << ", dimension " << d);
        CHECK(cells.size() == n);
      }
    }
  }
  // Dimensions 1 and 2 form a (0, m, 2)-net: 16 points, one in each of the 4 × 4 cells.
  const auto p = sobol_design(16, 2, 3);
  std::set<std::size_t> cells;
  for (const auto& x : p)
    cells.insert(static_cast<std::size_t>(x[0] * 4) * 4 + static_cast<std::size_t>(x[1] * 4));
  CHECK(cells.size() == 16);
  CHECK(sobol_design(8, 3, 5) == sobol_design(8, 3, 5));
  CHECK(sobol_design(8, 3, 5) != sobol_design(8, 3, 6));
  CHECK_THROWS(sobol_design(4, 17, 1));
}

TEST_CASE("Latin hypercube and grid designs", "[sweep][design]") {
  const auto p = latin_hypercube_design(10, 4, 11);
  for (int d = 0; d < 4; ++d) {
    std::set<std::size_t> strata;
    for (const auto& x : p) strata.insert(static_cast<std::size_t>(x[d] * 10));
    CHECK(strata.size() == 10);
  }
  CHECK(latin_hypercube_design(10, 4, 11) == p);
  const auto g = full_grid_design({3, 2});
  REQUIRE(g.size() == 6);
  CHECK(g[0] == std::vector<double>{0.0, 0.0});
  CHECK(g[1] == std::vector<double>{0.0, 1.0});
  CHECK(g[5] == std::vector<double>{1.0, 1.0});
  CHECK(g[2] == std::vector<double>{0.5, 0.0});
}

TEST_CASE("A sweep expands into validated runs named by the hash of their scenario", "[sweep]") {
  Json doc = block_sweep();
  doc["parameters"].push_back({{"name", "strength_x"},
                               {"multiply", {"/bond/params/tensile_strength"}},
                               {"values", {1.0, 3.0}}});
  doc["design"] = {{"type", "grid"}, {"levels", 2}};
  doc["realisations"] = {{"seeds", {4, 5}}};
  const auto spec =
      load_sweep_file(write_beside_fixtures(doc, "sweep.json"), test::builtin_registry());
  const auto runs = expand_sweep(spec, test::builtin_registry());
  REQUIRE(runs.size() == 8);  // 2 × 2 points × 2 seeds
  std::set<std::string> hashes;
  const double base_tensile =
      spec.base.document["bond"]["params"]["tensile_strength"].get<double>();
  for (const auto& r : runs) {
    hashes.insert(r.hash);
    CHECK(r.hash.size() == 16);
    CHECK(r.document["seed"] == r.seed);
    CHECK(r.document["bond"]["params"]["youngs_modulus"].get<double>() == r.values[0]);
    CHECK(r.document["bond"]["params"]["tensile_strength"].get<double>() ==
          Approx(base_tensile * r.values[1]).epsilon(1e-15));
  }
  CHECK(hashes.size() == 8);
  CHECK(runs[0].values[0] == Approx(1e8));
  CHECK(runs.back().values[0] == Approx(1e9));
  // The same sweep gives the same runs (the hash is what makes a sweep resumable).
  const auto again = expand_sweep(spec, test::builtin_registry());
  for (std::size_t i = 0; i < runs.size(); ++i) CHECK(again[i].hash == runs[i].hash);
}

TEST_CASE("Strength seeds vary on one packing; packing seeds vary the packing", "[sweep]") {
  Json doc = {{"name", "pellet"},
              {"base", "small_pellet_uniaxial.json"},
              {"parameters", {{{"pointer", "/bond/params/tensile_cov"}, {"values", {0.5}}}}},
              {"design", {{"type", "grid"}}},
              {"realisations", {{"seeds", {1, 2}}}}};
  auto spec = load_sweep_file(write_beside_fixtures(doc, "sweep.json"), test::builtin_registry());
  auto runs = expand_sweep(spec, test::builtin_registry());
  REQUIRE(runs.size() == 2);
  CHECK(runs[0].document["particles"]["packing_seed"] ==
        runs[1].document["particles"]["packing_seed"]);
  CHECK(runs[0].document["seed"] != runs[1].document["seed"]);
  doc["realisations"]["packing_seeds"] = {3, 4};
  spec = load_sweep_file(write_beside_fixtures(doc, "sweep.json"), test::builtin_registry());
  runs = expand_sweep(spec, test::builtin_registry());
  REQUIRE(runs.size() == 4);
  CHECK(runs[0].document["particles"]["packing_seed"] == 3);
  CHECK(runs[3].document["particles"]["packing_seed"] == 4);
}

TEST_CASE("Choice parameters set discrete options; overrides apply to every run", "[sweep]") {
  Json doc = block_sweep();
  doc["parameters"] = {
      {{"name", "moment"},
       {"pointer", "/bond/params/bending_moment"},
       {"choices", {"larger_end", "mean_of_ends", "mid_span"}}},
      {{"pointer", "/bond/params/shared_normal_draw"}, {"choices", {false, true}}}};
  doc["design"] = {{"type", "grid"}};
  doc["overrides"] = {{"/bond/params/tensile_strength", 5e7}};
  const auto spec =
      load_sweep_file(write_beside_fixtures(doc, "sweep.json"), test::builtin_registry());
  const auto runs = expand_sweep(spec, test::builtin_registry());
  REQUIRE(runs.size() == 6);  // every option of each by default
  std::set<std::pair<std::string, bool>> seen;
  for (const auto& r : runs) {
    const Json& b = r.document["bond"]["params"];
    CHECK(b["tensile_strength"].get<double>() == 5e7);
    seen.insert({b["bending_moment"].get<std::string>(), b["shared_normal_draw"].get<bool>()});
    CHECK(spec.parameters[0].display(r.values[0]) == b["bending_moment"].get<std::string>());
  }
  CHECK(seen.size() == 6);
  CHECK(spec.parameters[1].display(1.0) == "true");
  // A list design names options by index.
  doc["design"] = {{"type", "list"}, {"values", {{2, 0}}}};
  const auto listed = expand_sweep(
      load_sweep_file(write_beside_fixtures(doc, "sweep.json"), test::builtin_registry()),
      test::builtin_registry());
  REQUIRE(listed.size() == 1);
  CHECK(listed[0].document["bond"]["params"]["bending_moment"] == "mid_span");
}

TEST_CASE("sweep.md escapes '|' in names, options and labels: every row keeps its columns",
          "[sweep][escaping]") {
  Json doc = block_sweep();
  doc["parameters"] = {{{"name", "moment|choice"},
                        {"pointer", "/bond/params/bending_moment"},
                        {"choices", {"larger_end", "mid_span"}}}};
  doc["design"] = {{"type", "grid"}};
  const auto spec =
      load_sweep_file(write_beside_fixtures(doc, "sweep.json"), test::builtin_registry());
  auto runs = expand_sweep(spec, test::builtin_registry());
  REQUIRE(runs.size() == 2);
  runs[0].label = "a|b\nc";
  const std::vector<RunOutcome> outcomes(runs.size(),
                                         RunOutcome{"not_run", "", "", Json::object()});
  const fs::path dir = fs::temp_directory_path() / ("pelletdem_md_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_sweep_tables(dir, spec.name, spec.parameters, runs, outcomes);
  std::ifstream md(dir / "sweep.md");
  std::string line;
  std::size_t rows = 0;
  const auto unescaped_pipes = [](const std::string& l) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < l.size(); ++i) n += l[i] == '|' && (i == 0 || l[i - 1] != '\\');
    return n;
  };
  while (std::getline(md, line)) {
    if (line.empty() || line[0] != '|') continue;
    ++rows;
    CHECK(unescaped_pipes(line) == 1 + 1 + 1 + 6);  // point, the parameter, test … unfinished
  }
  CHECK(rows == 2 + 2);  // header, rule, two points
  CHECK(markdown_cell("x|y\\z\n") == "x\\|y\\\\z ");
  fs::remove_all(dir);
}

TEST_CASE("Bad sweep files are refused naming the pointer", "[sweep][errors]") {
  const std::vector<BadFile> cases = {
      {"no base", [](Json& d) { d.erase("base"); }, "/base"},
      {"missing base file", [](Json& d) { d["base"] = "nope.json"; }, "/base: file not found"},
      {"unknown design", [](Json& d) { d["design"]["type"] = "random"; }, "/design/type"},
      {"list point of the wrong size",
       [](Json& d) {
         d["design"]["values"][1] = {1e8, 2e8};
       },
       "/design/values/1: has 2 values"},
      {"misspelt pointer",
       [](Json& d) { d["parameters"][0]["pointer"] = "/bond/parms/youngs_modulus"; },
       "/design/values/0 (/bond/parms/youngs_modulus): the scenario has no /bond/parms"},
      {"an invalid variant", [](Json& d) { d["design"]["values"][1] = {-5.0}; },
       "/design/values/1: the scenario it makes is invalid: /bond/params/youngs_modulus"},
      {"multiply a non-number",
       [](Json& d) {
         d["parameters"][0].erase("pointer");
         d["parameters"][0]["multiply"] = {"/bond/model"};
       },
       "/design/values/0 (/bond/model): the base scenario has no number"},
      {"log scale from 0", [](Json& d) { d["parameters"][0]["min"] = 0.0; }, "/parameters/0/min"},
      {"max below min", [](Json& d) { d["parameters"][0]["max"] = 1.0; }, "/parameters/0/max"},
      {"sobol without points",
       [](Json& d) {
         d["design"] = {{"type", "sobol"}};
       },
       "/design/points"},
      {"grid without levels",
       [](Json& d) {
         d["design"] = {{"type", "grid"}};
       },
       "/parameters/0: a grid needs values"},
      {"packing seeds of inline spheres",
       [](Json& d) {
         d["realisations"] = {{"packing_seeds", {1}}};
       },
       "/realisations/packing_seeds"},
      {"unsafe name", [](Json& d) { d["name"] = "../x"; }, "/name"},
      {"choice index out of range",
       [](Json& d) {
         d["parameters"][0] = {{"pointer", "/bond/params/bending_moment"},
                               {"choices", {"larger_end", "mid_span"}}};
         d["design"]["values"] = {{0.0}, {2.0}};
       },
       "/design/values/1/0: must be an index into the choices"},
      {"choice grid value out of range",
       [](Json& d) {
         d["parameters"][0] = {{"pointer", "/bond/params/bending_moment"},
                               {"choices", {"larger_end"}},
                               {"values", {1}}};
       },
       "/parameters/0/values/0: must be an index into choices"},
      {"choice that the bond model refuses",
       [](Json& d) {
         d["parameters"][0] = {{"pointer", "/bond/params/bending_moment"}, {"choices", {"middle"}}};
         d["design"] = {{"type", "grid"}};
       },
       "/design (point 0): the scenario it makes is invalid: /bond/params/bending_moment"},
      {"override at a misspelt pointer",
       [](Json& d) {
         d["overrides"] = {{"/bond/parms/x", 1}};
       },
       "/overrides/~1bond~1parms~1x: the scenario has no /bond/parms"},
      {"pointer and multiply together",
       [](Json& d) { d["parameters"][0]["multiply"] = {"/bond/params/tensile_strength"}; },
       "/parameters/0"},
  };
  check_bad_files(block_sweep(), cases, [](const Json& doc) {
    const auto spec =
        load_sweep_file(write_beside_fixtures(doc, "sweep.json"), test::builtin_registry());
    expand_sweep(spec, test::builtin_registry());
  });
}

TEST_CASE("Bad calibration files are refused naming the pointer", "[calibration][errors]") {
  const Json good = Json::parse(std::ifstream(kFixtures / "block_calibration.json"));
  const std::vector<BadFile> cases = {
      {"target without sd",
       [](Json& d) {
         d["targets"]["inline"]["uniaxial"]["E_MPa"] = {300, 0};
       },
       "/targets/uniaxial/E_MPa"},
      {"KPI without target", [](Json& d) { d["kpis"] = {"peak_stress"}; },
       "/targets/uniaxial: has no target for peak_stress"},
      {"test of the wrong protocol",
       [](Json& d) {
         d["tests"] = {{"diametrical", "cubic_block_uniaxial.json"}};
       },
       "/tests/diametrical"},
      {"parameter without bounds", [](Json& d) { d["parameters"][0].erase("min"); },
       "/parameters/0"},
      {"start outside the bounds", [](Json& d) { d["parameters"][0]["start"] = 5e9; },
       "/parameters/0/start"},
      {"unknown pellet",
       [](Json& d) {
         d["targets"] = {{"file", "../../../data/paper_tables.json"}, {"pellet", "XYZ"}};
       },
       "/targets"},
      {"both target kinds", [](Json& d) { d["targets"]["file"] = "x.json"; },
       "/targets: needs exactly one"},
      {"unknown algorithm",
       [](Json& d) {
         d["optimizer"] = {{"algorithm", "magic"}};
       },
       "/optimizer/algorithm"},
      {"override at a missing place",
       [](Json& d) {
         d["overrides"] = {{"/bond/parms/x", 1}};
       },
       "/overrides/~1bond~1parms~1x: the scenario has no /bond/parms"},
      {"override that breaks the scenario",
       [](Json& d) {
         d["overrides"] = {{"/bond/params/poisson_ratio", 7}};
       },
       "/overrides: make an invalid scenario: /bond/params/poisson_ratio"},
  };
  check_bad_files(good, cases, [](const Json& doc) {
    load_calibration_file(write_beside_fixtures(doc, "cal.json"), test::builtin_registry());
  });
  // Targets from the paper's tables, as a user's file would give them.
  Json doc = good;
  doc["targets"] = {
      {"file", (fs::path(PELLETDEM_SOURCE_DIR) / "data" / "paper_tables.json").string()},
      {"pellet", "TMW"}};
  const auto spec =
      load_calibration_file(write_beside_fixtures(doc, "cal.json"), test::builtin_registry());
  CHECK(spec.targets.at("uniaxial").at("youngs_modulus").mean == Approx(324e6));
  CHECK(spec.targets.at("uniaxial").at("youngs_modulus").sd == Approx(86e6));
  // Overrides reach every test's base scenario.
  doc["overrides"] = {{"/bond/params/poisson_ratio", 0.25}};
  const auto with =
      load_calibration_file(write_beside_fixtures(doc, "cal.json"), test::builtin_registry());
  CHECK(with.tests.at("uniaxial").document["bond"]["params"]["poisson_ratio"] == 0.25);
}
