// SPDX-License-Identifier: MIT
// Scenario validation: each malformed scenario (the minimal valid one with one
// JSON Patch applied) must fail before a step runs with an InputError naming
// the exact JSON pointer of the offending value and a readable rule.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/json_file.hpp>
#include <pelletdem/measured_curve.hpp>
#include <pelletdem/packing_csv.hpp>
#include <pelletdem/scenario.hpp>
#include <pelletdem/schema_validation.hpp>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {

using Json = nlohmann::json;
using Catch::Matchers::Contains;

struct MalformedCase {
  std::string name;
  Json patch;            ///< RFC 6902 JSON Patch applied to minimal_scenario()
  std::string pointer;   ///< expected InputError::pointer(), exactly
  std::string fragment;  ///< expected part of InputError::rule()
};

Json plane(const std::string& name, const std::string& material, const Json& normal = {0, 0, 1}) {
  return {{"name", name},
          {"model", "plane"},
          {"material", material},
          {"params", {{"point", {0, 0, -1e-3}}, {"normal", normal}}}};
}

Json lattice_generator(double spacing) {
  return {{"model", "lattice"},
          {"params", {{"counts", {2, 1, 1}}, {"radius", 1e-3}, {"spacing", spacing}}}};
}

Json op(const std::string& kind, const std::string& path, Json value = nullptr) {
  Json o{{"op", kind}, {"path", path}};
  if (kind != "remove") o["value"] = std::move(value);
  return o;
}

const std::vector<MalformedCase>& malformed_cases() {
  static const std::vector<MalformedCase> cases{
      // Scenario schema: keys, types, ranges, required members.
      {"unknown top-level key", {op("add", "/colour", "red")}, "/colour", "unknown key"},
      {"unknown key in a material",
       {op("add", "/materials/grain/hardness", 3.0)},
       "/materials/grain/hardness",
       "unknown key"},
      {"string for youngs_modulus",
       {op("replace", "/materials/grain/youngs_modulus", "15e9")},
       "/materials/grain/youngs_modulus",
       "must be of type number"},
      {"restitution 0",
       {op("replace", "/interactions/0/restitution", 0)},
       "/interactions/0/restitution",
       "must be in (0, 1]"},
      {"restitution 1.5",
       {op("replace", "/interactions/0/restitution", 1.5)},
       "/interactions/0/restitution",
       "must be in (0, 1]"},
      {"negative friction",
       {op("replace", "/interactions/1/friction", -0.1)},
       "/interactions/1/friction",
       "must be >= 0"},
      {"poisson_ratio 0.5",
       {op("replace", "/materials/plate/poisson_ratio", 0.5)},
       "/materials/plate/poisson_ratio",
       "must be in (-1, 0.5)"},
      {"zero density",
       {op("replace", "/materials/grain/density", 0)},
       "/materials/grain/density",
       "must be > 0"},
      {"missing name", {op("remove", "/name")}, "/name", "is required"},
      {"empty name", {op("replace", "/name", "")}, "/name", "must not be empty"},
      {"string seed", {op("add", "/seed", "seven")}, "/seed", "must be of type integer"},
      {"missing /stop", {op("remove", "/stop")}, "/stop", "is required"},
      {"empty stop object", {op("replace", "/stop", Json::object())}, "/stop", "must not be empty"},
      {"max_steps 0", {op("replace", "/stop/max_steps", 0)}, "/stop/max_steps", "must be >= 1"},
      {"no interactions",
       {op("replace", "/interactions", Json::array())},
       "/interactions",
       "1 or more items"},
      {"interaction missing restitution",
       {op("remove", "/interactions/0/restitution")},
       "/interactions/0/restitution",
       "is required"},
      {"interaction with three materials",
       {op("add", "/interactions/0/materials/-", "grain")},
       "/interactions/0/materials",
       "must have exactly 2 items"},
      {"unknown key in an inline particle",
       {op("add", "/particles/inline/0/mass", 1e-5)},
       "/particles/inline/0/mass",
       "unknown key"},
      {"negative radius",
       {op("replace", "/particles/inline/1/radius", -1e-3)},
       "/particles/inline/1/radius",
       "must be > 0"},
      {"position with 2 components",
       {op("replace", "/particles/inline/0/position", {0, 0})},
       "/particles/inline/0/position",
       "must have exactly 3 items"},
      {"velocity component of the wrong type",
       {op("add", "/particles/inline/0/velocity", {0, "fast", 0})},
       "/particles/inline/0/velocity/1",
       "must be of type number"},
      {"gravity vector with 2 components",
       {op("add", "/gravity", {0, -9.81})},
       "/gravity",
       "must have exactly 3 items"},
      {"unknown time step mode",
       {op("add", "/time_step", {{"mode", "adaptive"}})},
       "/time_step/mode",
       "must be one of"},
      {"rayleigh_fraction above 1",
       {op("add", "/time_step", {{"rayleigh_fraction", 1.5}})},
       "/time_step/rayleigh_fraction",
       "must be in (0, 1]"},
      {"contact without model", {op("remove", "/contact/model")}, "/contact/model", "is required"},
      {"geometry without material",
       {op("add", "/geometry", {{{"name", "floor"}, {"model", "plane"}}})},
       "/geometry/0/material",
       "is required"},
      {"domain with max below min",
       {op("add", "/domain", {{"min", {-1, -1, -1}}, {"max", {1, -1, 1}}})},
       "/domain/max",
       "must exceed"},

      // Plugins and plugin parameter schemas.
      {"unknown contact model",
       {op("replace", "/contact/model", "hooke")},
       "/contact/model",
       "unknown contact model"},
      {"unknown key in /contact/params",
       {op("add", "/contact/params", {{"rolling_modle", "cdt"}})},
       "/contact/params/rolling_modle",
       "unknown key"},
      {"wrong enum for rolling_model",
       {op("add", "/contact/params", {{"rolling_model", "viscous"}})},
       "/contact/params/rolling_model",
       "must be one of"},
      {"rolling_damping_ratio above 1",
       {op("add", "/contact/params", {{"rolling_damping_ratio", 2.0}})},
       "/contact/params/rolling_damping_ratio",
       "must be in [0, 1]"},
      {"unknown geometry model",
       {op("add", "/geometry",
           {{{"name", "floor"}, {"model", "sphere_wall"}, {"material", "plate"}}})},
       "/geometry/0/model",
       "unknown geometry model"},
      {"plane without normal",
       {op("add", "/geometry",
           {{{"name", "floor"},
             {"model", "plane"},
             {"material", "plate"},
             {"params", {{"point", {0, 0, 0}}}}}})},
       "/geometry/0/params/normal",
       "is required"},
      {"plane normal zero",
       {op("add", "/geometry", {plane("floor", "plate", {0, 0, 0})})},
       "/geometry/0/params/normal",
       "must be a non-zero vector"},
      {"duplicate geometry names",
       {op("add", "/geometry", {plane("floor", "plate"), plane("floor", "plate")})},
       "/geometry/1/name",
       "duplicate geometry name"},
      {"unknown bond model",
       {op("add", "/bond", {{"model", "no_such_bond"}})},
       "/bond/model",
       "unknown bond model"},
      {"bond without model", {op("add", "/bond", Json::object())}, "/bond/model", "is required"},

      // Semantic checks: materials, interactions, particle sources, time step.
      {"interaction naming an unknown material",
       {op("replace", "/interactions/1/materials/1", "steel")},
       "/interactions/1/materials/1",
       "unknown material 'steel'"},
      {"particle material unknown",
       {op("replace", "/particles/material", "sand")},
       "/particles/material",
       "unknown material 'sand'"},
      {"inline particle material unknown",
       {op("add", "/particles/inline/1/material", "sand")},
       "/particles/inline/1/material",
       "unknown material 'sand'"},
      {"geometry material unknown",
       {op("add", "/geometry", {plane("floor", "steel")})},
       "/geometry/0/material",
       "unknown material 'steel'"},
      {"duplicate interaction",
       {op("add", "/interactions/-",
           {{"materials", {"plate", "grain"}},
            {"friction", 0.3},
            {"rolling_friction", 0.0},
            {"restitution", 0.5}})},
       "/interactions/2/materials",
       "duplicate interaction"},
      {"missing particle-geometry interaction",
       {op("remove", "/interactions/1"), op("add", "/geometry", {plane("floor", "plate")})},
       "/interactions",
       "missing interaction between materials 'grain' and 'plate'"},
      {"missing interaction between two particle materials",
       {op("add", "/particles/inline/1/material", "plate"), op("remove", "/interactions/0")},
       "/interactions",
       "missing interaction between materials 'grain' and 'grain'"},
      {"particles with both inline and generator",
       {op("add", "/particles/generator", lattice_generator(3e-3))},
       "/particles",
       "exactly one of"},
      {"particles with no source",
       {op("remove", "/particles/inline")},
       "/particles",
       "exactly one of"},
      {"empty inline list",
       {op("replace", "/particles/inline", Json::array())},
       "/particles/inline",
       "1 or more items"},
      {"file source pointing at a missing file",
       {op("remove", "/particles/inline"),
        op("add", "/particles/file", {{"path", "no_such_packing.csv"}})},
       "/particles/file/path",
       "file not found"},
      {"unknown packing generator",
       {op("remove", "/particles/inline"),
        op("add", "/particles/generator", {{"model", "poisson_disc"}})},
       "/particles/generator/model",
       "unknown packing model"},
      {"lattice without radius",
       {op("remove", "/particles/inline"),
        op("add", "/particles/generator", lattice_generator(3e-3)),
        op("remove", "/particles/generator/params/radius")},
       "/particles/generator/params/radius",
       "is required"},
      {"lattice spacing too small",
       {op("remove", "/particles/inline"),
        op("add", "/particles/generator", lattice_generator(1.5e-3))},
       "/particles/generator/params/spacing",
       "must be at least 2*radius"},
      {"fixed time step without value",
       {op("add", "/time_step", {{"mode", "fixed"}})},
       "/time_step/value",
       "is required"},
      {"value with the auto time step",
       {op("add", "/time_step", {{"mode", "auto"}, {"value", 1e-8}})},
       "/time_step/value",
       "only allowed"},
      {"fixed time step above the Rayleigh limit",
       {op("add", "/time_step", {{"mode", "fixed"}, {"value", 1.0}})},
       "/time_step/value",
       "exceeds the stable limit"},
      // Found in review: pointer escaping, quotes in key names, and input that only shows with
      // particles placed.
      {"material name with a slash, unknown key",
       {op("add", "/materials/a~1b",
           {{"youngs_modulus", 1e9}, {"poisson_ratio", 0.3}, {"density", 1000}, {"hard", 1}})},
       "/materials/a~1b/hard",
       "unknown key"},
      {"material name with a tilde, wrong type",
       {op("add", "/materials/a~0b",
           {{"youngs_modulus", "x"}, {"poisson_ratio", 0.3}, {"density", 1000}})},
       "/materials/a~0b/youngs_modulus",
       "must be of type number"},
      {"unknown key containing a quote", {op("add", "/it's", 1)}, "/it's", "unknown key"},
      {"empty material name",
       {op("add", "/materials/",
           {{"youngs_modulus", 1e9}, {"poisson_ratio", 0.3}, {"density", 1000}})},
       "/materials",
       "must not be empty"},
      {"domain that excludes a particle",
       {op("add", "/domain", {{"min", {-1, -1, -1}}, {"max", {1e-3, 1, 1}}})},
       "/domain",
       "lies outside the domain"},
      {"two particles at the same position",
       {op("replace", "/particles/inline/1/position", {0, 0, 0})},
       "/particles",
       "coincident centres"},
      {"bond model with both CRM and target CN",
       {op("add", "/bond",
           {{"model", "timoshenko_beam"},
            {"contact_radius_multiplier", 1.1},
            {"target_coordination_number", 2.0},
            {"params", {{"youngs_modulus", 1e9}, {"poisson_ratio", 0.3}}}})},
       "/bond/target_coordination_number",
       "not both"},
      {"bond params missing E",
       {op("add", "/bond", {{"model", "timoshenko_beam"}, {"params", {{"poisson_ratio", 0.3}}}})},
       "/bond/params/youngs_modulus",
       "is required"},
  };
  return cases;
}

/// Applies the case's patch (a bad path throws json::exception and fails the case), then
/// validates and builds: both together must raise the expected InputError.
void expect_input_error(const MalformedCase& c) {
  const Json doc = pelletdem::test::minimal_scenario().patch(c.patch);
  auto& registry = pelletdem::test::builtin_registry();
  const auto attempt = [&] {
    const auto scenario = pelletdem::load_scenario(doc, ".", registry);
    return pelletdem::build_simulation(scenario, registry);
  };
  REQUIRE_THROWS_AS(attempt(), pelletdem::InputError);
  try {
    (void)attempt();
  } catch (const pelletdem::InputError& e) {
    INFO("what(): " << e.what());
    CHECK(e.pointer() == c.pointer);
    CHECK_THAT(e.rule(), Contains(c.fragment));
    CHECK(std::string(e.what()) == e.pointer() + ": " + e.rule());
  }
}

}  // namespace

TEST_CASE("the minimal scenario validates and builds", "[schema]") {
  const auto doc = pelletdem::test::minimal_scenario();
  auto& registry = pelletdem::test::builtin_registry();
  const auto scenario = pelletdem::load_scenario(doc, ".", registry);
  CHECK(scenario.name() == "minimal");
  const auto sim = pelletdem::build_simulation(scenario, registry);
  REQUIRE(sim);
  CHECK(sim->particles.size() == 2);
  CHECK(sim->dt > 0.0);
  CHECK(sim->geometry.empty());
}

TEST_CASE("malformed scenarios name the JSON pointer and the rule", "[schema]") {
  const auto& cases = malformed_cases();
  REQUIRE(cases.size() >= 20);
  for (const auto& c : cases) {
    DYNAMIC_SECTION(c.name) {
      INFO("case: " << c.name << "\npatch: " << c.patch.dump());
      expect_input_error(c);
    }
  }
}

TEST_CASE("apply_schema_defaults fills the scenario schema's defaults", "[schema]") {
  Json doc = pelletdem::test::minimal_scenario();
  pelletdem::apply_schema_defaults(pelletdem::scenario_schema(), doc);
  CHECK(doc.at("seed") == 1);
  CHECK(doc.at("gravity") == Json::array({0, 0, 0}));
  CHECK(doc.at("plugins") == Json::array());
  CHECK(doc.at("geometry") == Json::array());
  CHECK(doc.at("bond").is_null());
  CHECK(doc.at("time_step").at("mode") == "auto");
  CHECK(doc.at("time_step").at("rayleigh_fraction") == 0.25);
  CHECK(doc.at("neighbor").at("skin_fraction") == 0.4);
  CHECK(doc.at("output").at("vtk_frames") == 20);
  CHECK(doc.at("contact").at("params") == Json::object());
  // Through "items" and "$ref": every inline particle gets its defaults.
  for (const auto& p : doc.at("particles").at("inline")) {
    CHECK(p.at("velocity") == Json::array({0, 0, 0}));
    CHECK(p.at("angular_velocity") == Json::array({0, 0, 0}));
    CHECK(p.at("kinematic") == false);
  }

  SECTION("given values are kept") {
    Json given = pelletdem::test::minimal_scenario();
    given["seed"] = 7;
    given["gravity"] = {0, 0, -9.81};
    given["time_step"] = {{"mode", "fixed"}, {"value", 1e-8}};
    pelletdem::apply_schema_defaults(pelletdem::scenario_schema(), given);
    CHECK(given.at("seed") == 7);
    CHECK(given.at("gravity") == Json::array({0, 0, -9.81}));
    CHECK(given.at("time_step").at("mode") == "fixed");
    CHECK(given.at("time_step").at("value") == 1e-8);
  }
}

TEST_CASE("load_scenario fills scenario and plugin parameter defaults", "[schema]") {
  const auto scenario = pelletdem::load_scenario(pelletdem::test::minimal_scenario(), ".",
                                                 pelletdem::test::builtin_registry());
  const Json& doc = scenario.document;
  CHECK(doc.at("seed") == 1);
  CHECK(doc.at("gravity") == Json::array({0, 0, 0}));
  CHECK(doc.at(Json::json_pointer("/contact/params/rolling_model")) == "cdt");
  CHECK(doc.at(Json::json_pointer("/contact/params/clip_attractive_normal")) == false);
  CHECK(doc.at(Json::json_pointer("/contact/params/limit_rolling_torque")) == true);

  SECTION("the plugin schema alone fills /contact/params") {
    const auto* info =
        pelletdem::test::builtin_registry().find(pelletdem::PluginKind::contact, "hertz_mindlin");
    REQUIRE(info != nullptr);
    Json params = Json::object();
    pelletdem::apply_schema_defaults(Json::parse(info->parameter_schema), params);
    CHECK(params.at("rolling_model") == "cdt");
    CHECK(params.at("rolling_damping_ratio") == 0.3);
  }
}

TEST_CASE("Repeated JSON keys and CSV columns are errors, never last-one-wins",
          "[schema][duplicates]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pelletdem_dup_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  struct Case {
    const char* text;
    const char* pointer;
  };
  const std::vector<Case> cases = {
      {R"({"name": "a", "name": "b"})", "/name"},
      {R"({"stop": {"max_steps": 1, "max_steps": 2}})", "/stop/max_steps"},
      {R"({"particles": {"inline": [{"radius": 1}, {"radius": 1, "radius": 2}]}})",
       "/particles/inline/1/radius"},
      {R"({"a": [1, [2, 3], {"b/c": 1, "b/c": 2}]})", "/a/2/b~1c"},
  };
  for (const auto& c : cases) {
    std::ofstream(dir / "dup.json") << c.text;
    std::string pointer = "<no error>";
    try {
      pelletdem::read_json_file(dir / "dup.json");
    } catch (const pelletdem::InputError& e) {
      pointer = e.pointer();
      CHECK(e.rule().find("duplicate key") != std::string::npos);
    }
    INFO(c.text);
    CHECK(pointer == c.pointer);
  }
  // Through the scenario loader too.
  std::ofstream(dir / "scenario.json") << R"({"name": "x", "seed": 1, "seed": 2})";
  CHECK_THROWS_WITH(
      pelletdem::load_scenario_file(dir / "scenario.json", pelletdem::test::builtin_registry()),
      Catch::Contains("/seed: duplicate key"));
  // A packing CSV with x twice (it used to put the sphere at the second x).
  std::ofstream(dir / "p.csv") << "x,y,z,r,x\n0,0,0,1e-3,5\n";
  CHECK_THROWS_WITH(
      pelletdem::read_packing_csv(dir / "p.csv", "/particles/file/path", std::nullopt),
      Catch::Contains("duplicate column 'x'"));
  std::ofstream(dir / "c.csv") << "displacement_m,force_N,force_N\n0,1,2\n";
  CHECK_THROWS_WITH(pelletdem::read_measured_curve(dir / "c.csv", {false, 6e-3, 20e-3}),
                    Catch::Contains("duplicate column 'force_N'"));
}

TEST_CASE("A number beyond the double range is invalid input and not an internal error",
          "[schema]") {
  // Found by the scenario fuzzer (tests/fuzz/corpus/scenario/number_overflow.json): nlohmann
  // reports the overflow as out_of_range, which escaped as an internal error (exit 4).
  for (const char* text : {R"({"seed": 1e999})", R"({"a": [-2e400]})"}) {
    INFO(text);
    try {
      (void)pelletdem::parse_json_strict(text, "case.json");
      FAIL("no error");
    } catch (const pelletdem::InputError& e) {
      CHECK(e.pointer() == "/");
      CHECK(e.rule().find("case.json is not valid JSON") == 0);
      CHECK(e.rule().find("overflow") != std::string::npos);
    }
  }
}

TEST_CASE("Integers follow JSON Schema and a $schema key is accepted", "[schema]") {
  auto& registry = pelletdem::test::builtin_registry();
  auto doc = pelletdem::test::minimal_scenario();
  doc["$schema"] = "../schemas/scenario.schema.json";
  doc["stop"]["max_steps"] = 10;
  doc["output"] = {{"vtk_frames", 2.0}};  // a number with a zero fraction is an integer
  doc["seed"] = 7.0;
  const auto scenario = pelletdem::load_scenario(doc, ".", registry);
  CHECK(scenario.definition.output.vtk_frames == 2);
  CHECK(scenario.definition.seed == 7);
  doc["output"]["vtk_frames"] = 2.5;
  try {
    (void)pelletdem::load_scenario(doc, ".", registry);
    FAIL("2.5 was taken as an integer");
  } catch (const pelletdem::InputError& e) {
    CHECK(e.pointer() == "/output/vtk_frames");
  }
}

TEST_CASE("The scenario schema itself states the presence rules validate enforces", "[schema]") {
  // Checked against the schema alone (as an editor would), not through the typed definition:
  // each rule's failure names the key it is about and says the rule.
  const Json& schema = pelletdem::scenario_schema();
  const auto failure = [&](const Json& doc) {
    try {
      pelletdem::validate_against_schema(schema, doc);
    } catch (const pelletdem::InputError& e) {
      return e.pointer() + ": " + e.rule();
    }
    return std::string("valid");
  };
  const Json base = pelletdem::test::minimal_scenario();
  REQUIRE(failure(base) == "valid");
  Json two_sources = base;
  two_sources["particles"]["file"] = {{"path", "p.csv"}};
  CHECK_THAT(failure(two_sources), Contains("/particles: exactly one of 'inline', 'file'"));
  Json no_source = base;
  no_source["particles"].erase("inline");
  CHECK_THAT(failure(no_source), Contains("/particles: exactly one of"));
  Json fixed = base;
  fixed["time_step"] = {{"mode", "fixed"}};
  CHECK_THAT(failure(fixed), Contains("/time_step/value: is required here"));
  Json auto_value = base;
  auto_value["time_step"] = {{"value", 1e-8}};
  CHECK_THAT(failure(auto_value), Contains("/time_step/value: is not allowed here"));
  Json both = base;
  both["bond"] = {{"model", "timoshenko_beam"},
                  {"contact_radius_multiplier", 1.1},
                  {"target_coordination_number", 3.0}};
  CHECK_THAT(failure(both), Contains("/bond/target_coordination_number: is not allowed here"));
  Json imported = base;  // an imported bond list takes no CRM: the key given is named
  imported["bond"] = {
      {"model", "timoshenko_beam"}, {"bonds_from_file", true}, {"contact_radius_multiplier", 1.1}};
  CHECK_THAT(failure(imported), Contains("/bond/contact_radius_multiplier: is not allowed here"));
  Json one_corner = base;
  one_corner["domain"] = {{"max", {1, 1, 1}}};
  CHECK_THAT(failure(one_corner), Contains("/domain/min: is required here"));
  Json no_plate = base;
  no_plate["protocol"] = {{"type", "diametrical"}};
  CHECK_THAT(failure(no_plate), Contains("/protocol/plate_material: is required here"));
  Json impact = base;
  impact["protocol"] = {{"type", "impact"}, {"plate_material", "grain"}};
  CHECK_THAT(failure(impact), Contains("/protocol: a uniaxial, diametrical or impact"));
  impact["protocol"]["impact_velocity"] = 2.0;
  CHECK(failure(impact) == "valid");
  impact["protocol"]["drop_height"] = 0.1;
  CHECK_THAT(failure(impact), Contains("/protocol: "));
  // A wrong value inside the object still wins over the object's presence rule.
  Json deeper = two_sources;
  deeper["particles"]["inline"][0]["radius"] = -1.0;
  CHECK_THAT(failure(deeper), Contains("/particles/inline/0/radius"));
}
