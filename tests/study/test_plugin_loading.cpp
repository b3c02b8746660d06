// SPDX-License-Identifier: MIT
// Plugin loader: a valid plugin, and every way a library can fail to be one
// (missing, not a plugin, other ABI, other build stamp, not an ELF file); the
// lifetime of plugin objects; PELLETDEM_PLUGIN_PATH; plugins named by a scenario.
#include <dlfcn.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <pelletdem/contact_model.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/plugin_registry.hpp>
#include <pelletdem/scenario.hpp>
#include <string>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using pelletdem::PluginError;
using pelletdem::PluginKind;
using pelletdem::PluginRegistry;

const fs::path kFixtureDir = PELLETDEM_TEST_FIXTURE_DIR;
const std::string kGoodName = "fixture_null_contact";

fs::path fixture(const std::string& file) {
  return kFixtureDir / file;
}

/// The message of the PluginError that loading `file` into a fresh registry raises ("" if none).
std::string load_error(const fs::path& file) {
  PluginRegistry registry;
  try {
    registry.load_file(file);
  } catch (const PluginError& e) {
    CHECK(registry.plugins().empty());  // nothing of a refused library is registered
    return e.what();
  }
  FAIL("loading " << file << " did not throw PluginError");
  return {};
}

/// True while the dynamic loader has `file` mapped (does not load it).
bool library_is_loaded(const fs::path& file) {
  void* h = dlopen(fs::canonical(file).c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (h == nullptr) return false;
  dlclose(h);
  return true;
}

/// Sets (or, with nullptr, unsets) an environment variable for one scope, then restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) previous_ = old;
    if (value != nullptr) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (previous_) {
      setenv(name_, previous_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> previous_;
};

/// A zero-load check: one overlapping pair and one wall contact through the model.
void check_writes_zero_loads(pelletdem::ContactModel& model) {
  pelletdem::ParticleStore particles;
  particles.add(pelletdem::ParticleInit{pelletdem::Vec3::Zero(), 1e-3}, 2500.0);
  particles.add(pelletdem::ParticleInit{pelletdem::Vec3(1.5e-3, 0, 0), 1e-3}, 2500.0);
  pelletdem::MaterialTable materials;
  materials.add(pelletdem::Material{"grain", 15e9, 0.25, 2500.0});
  model.prepare(materials);
  pelletdem::PairContactBatch pairs;
  pairs.push(0, 1, pelletdem::Vec3::UnitX(), 1.5e-3, 0.5e-3, pelletdem::Vec3::Zero(),
             pelletdem::Vec3::Zero());
  pelletdem::WallContactBatch walls;
  walls.push(0, 0, -pelletdem::Vec3::UnitZ(), 1e-4, pelletdem::Vec3::Zero());
  const std::vector<pelletdem::Index> wall_material{0};
  const pelletdem::ContactContext ctx{particles, materials, wall_material, 1e-7};
  model.evaluate(ctx, pairs, walls);
  REQUIRE(pairs.force_on_first.size() == 1);
  REQUIRE(walls.force_on_particle.size() == 1);
  CHECK(pairs.force_on_first[0] == pelletdem::Vec3::Zero());
  CHECK(pairs.torque_on_first[0] == pelletdem::Vec3::Zero());
  CHECK(pairs.torque_on_second[0] == pelletdem::Vec3::Zero());
  CHECK(walls.force_on_particle[0] == pelletdem::Vec3::Zero());
  CHECK(walls.torque_on_particle[0] == pelletdem::Vec3::Zero());
  CHECK(std::isinf(model.critical_timestep(ctx, pairs, walls)));
}

}  // namespace

TEST_CASE("a valid plugin library loads and makes its objects", "[plugins]") {
  PluginRegistry registry;
  registry.load_file(fixture("libfixture_good.so"));
  CHECK(registry.load_failures().empty());
  REQUIRE(registry.plugins().size() == 1);

  const pelletdem::PluginInfo* info = registry.find(PluginKind::contact, kGoodName);
  REQUIRE(info != nullptr);
  CHECK(info->kind == PluginKind::contact);
  CHECK(info->version == "0.0.1");
  CHECK(fs::equivalent(info->file, fixture("libfixture_good.so")));
  const auto schema = nlohmann::json::parse(info->parameter_schema);  // embedded schema text
  CHECK(schema.at("properties").contains("label"));
  CHECK(registry.find(PluginKind::geometry, kGoodName) == nullptr);  // kind is part of the key
  CHECK(registry.names(PluginKind::contact) == kGoodName);

  auto model = registry.create<pelletdem::ContactModel>(kGoodName);
  REQUIRE(model);
  model->configure(nlohmann::json{{"label", "x"}});
  check_writes_zero_loads(*model);

  SECTION("loading the same file again is a no-op") {
    registry.load_file(fixture("libfixture_good.so"));
    CHECK(registry.plugins().size() == 1);
    CHECK(registry.load_failures().empty());
  }
  SECTION("creating an unknown model names the loaded ones") {
    try {
      (void)registry.create<pelletdem::ContactModel>("no_such_model");
      FAIL("create() of an unknown model did not throw");
    } catch (const PluginError& e) {
      CHECK_THAT(e.what(), Contains("no_such_model") && Contains(kGoodName));
    }
  }
}

TEST_CASE("a missing plugin file is reported as not found", "[plugins]") {
  const std::string what = load_error(fixture("libfixture_does_not_exist.so"));
  CHECK_THAT(what, Contains("libfixture_does_not_exist.so"));
  CHECK_THAT(what, Contains("not found"));
}

TEST_CASE("an ordinary shared library is not a pelletdem plugin", "[plugins]") {
  const std::string what = load_error(fixture("libfixture_not_plugin.so"));
  CHECK_THAT(what, Contains("libfixture_not_plugin.so"));
  CHECK_THAT(what, Contains("not a pelletdem plugin"));
}

TEST_CASE("a plugin built for another ABI is refused with both symbol names", "[plugins]") {
  const std::string what = load_error(fixture("libfixture_abi_mismatch.so"));
  CHECK_THAT(what, Contains("libfixture_abi_mismatch.so"));
  CHECK_THAT(what, Contains("ABI mismatch"));
  CHECK_THAT(what, Contains("pelletdem_plugin_table_v999"));
  CHECK_THAT(what, Contains("pelletdem_plugin_table_v" + std::to_string(pelletdem::kPluginAbi)));
}

TEST_CASE("the build stamp names every version whose types cross the plugin boundary",
          "[plugins]") {
  const std::string stamp = PELLETDEM_BUILD_STAMP;
  CHECK_THAT(stamp, Contains("pelletdem-abi-" + std::to_string(pelletdem::kPluginAbi)));
  CHECK_THAT(stamp, Contains(" gcc-"));
  CHECK_THAT(stamp, Contains(" cxx-2020"));
  CHECK_THAT(stamp, Contains(" cxx11abi-1"));
  CHECK_THAT(stamp, Contains(" eigen-" + std::to_string(EIGEN_WORLD_VERSION) + "." +
                             std::to_string(EIGEN_MAJOR_VERSION) + "."));
  CHECK_THAT(stamp, Contains(" json-" + std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                             std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "."));
  const std::string sdk = PELLETDEM_SDK_HASH;
  CHECK(sdk.size() == 16);
  CHECK(sdk.find_first_not_of("0123456789abcdef") == std::string::npos);
  CHECK_THAT(stamp, Contains(" sdk-" + sdk));
}

TEST_CASE("a plugin with the right symbol but another build stamp is refused", "[plugins]") {
  const std::string what = load_error(fixture("libfixture_stamp_mismatch.so"));
  CHECK_THAT(what, Contains("libfixture_stamp_mismatch.so"));
  CHECK_THAT(what, Contains("stamp mismatch"));
  CHECK_THAT(what, Contains("fixture: wrong stamp"));  // the plugin's stamp
  CHECK_THAT(what, Contains(PELLETDEM_BUILD_STAMP));   // the core's stamp
}

TEST_CASE("a file that is not a shared library is refused, naming the file", "[plugins]") {
  const std::string what = load_error(fixture("fixture_garbage.so"));
  CHECK_THAT(what, Contains("fixture_garbage.so"));
  CHECK_THAT(what, !Contains("ABI"));
}

TEST_CASE("load_directory collects failures and still loads the good plugin", "[plugins]") {
  PluginRegistry registry;
  REQUIRE_NOTHROW(registry.load_directory(kFixtureDir));
  CHECK(registry.find(PluginKind::contact, kGoodName) != nullptr);
  CHECK(registry.find(PluginKind::contact, "fixture_stamp_mismatch_contact") == nullptr);
  CHECK(registry.plugins().size() == 1);

  const auto& failures = registry.load_failures();
  REQUIRE(failures.size() == 4);
  const auto failure_for = [&](const std::string& file) {
    for (const auto& f : failures) {
      if (f.find(file) != std::string::npos) return f;
    }
    return std::string();
  };
  CHECK_THAT(failure_for("libfixture_not_plugin.so"), Contains("not a pelletdem plugin"));
  CHECK_THAT(failure_for("libfixture_abi_mismatch.so"), Contains("ABI mismatch"));
  CHECK_THAT(failure_for("libfixture_stamp_mismatch.so"), Contains("stamp mismatch"));
  CHECK_FALSE(failure_for("fixture_garbage.so").empty());

  SECTION("a missing directory is a failure, not an exception") {
    REQUIRE_NOTHROW(registry.load_directory(kFixtureDir / "no_such_directory"));
    REQUIRE(registry.load_failures().size() == 5);
    CHECK_THAT(registry.load_failures().back(),
               Contains("no_such_directory") && Contains("not found"));
  }
}

TEST_CASE("plugin objects keep their library alive after the registry is gone", "[plugins]") {
  pelletdem::PluginHandle<pelletdem::ContactModel> model;
  {
    PluginRegistry registry;
    registry.load_file(fixture("libfixture_good.so"));
    model = registry.create<pelletdem::ContactModel>(kGoodName);
  }  // registry destroyed: only the handle holds the library now
  REQUIRE(model);
  CHECK(library_is_loaded(fixture("libfixture_good.so")));
  model->configure(nlohmann::json::object());  // virtual calls into the library
  check_writes_zero_loads(*model);

  // Moving the handle moves the library reference with it.
  pelletdem::PluginHandle<pelletdem::ContactModel> moved(std::move(model));
  REQUIRE(moved);
  CHECK(std::isinf(moved->critical_timestep(
      pelletdem::ContactContext{pelletdem::ParticleStore{}, pelletdem::MaterialTable{}, {}, 1e-7},
      {}, {})));
}

TEST_CASE("PELLETDEM_PLUGIN_PATH adds plugin directories", "[plugins]") {
  const char* before = std::getenv("PELLETDEM_PLUGIN_PATH");
  const std::string previous = before ? before : "";
  PluginRegistry registry;
  {
    // Two entries and an empty one: every non-empty entry is a directory to load.
    const std::string path =
        (kFixtureDir / "no_such_directory").string() + "::" + kFixtureDir.string();
    const ScopedEnv env("PELLETDEM_PLUGIN_PATH", path.c_str());
    registry.load_default_locations();
  }
  const char* after = std::getenv("PELLETDEM_PLUGIN_PATH");
  CHECK((after ? std::string(after) : std::string()) ==
        previous);  // restored (unset in a plain test run)
  CHECK(registry.find(PluginKind::contact, kGoodName) != nullptr);
  CHECK(registry.find(PluginKind::contact, "hertz_mindlin") != nullptr);  // built-in directory too
  bool missing_dir_reported = false;
  for (const auto& f : registry.load_failures()) {
    if (f.find("no_such_directory") != std::string::npos) missing_dir_reported = true;
  }
  CHECK(missing_dir_reported);

  SECTION("without the variable only the built-in directory is searched") {
    const ScopedEnv unset("PELLETDEM_PLUGIN_PATH", nullptr);
    PluginRegistry plain;
    plain.load_default_locations();
    CHECK(plain.find(PluginKind::contact, kGoodName) == nullptr);
    CHECK(plain.find(PluginKind::contact, "hertz_mindlin") != nullptr);
  }
}

TEST_CASE("a scenario can name an extra plugin library and use its model", "[plugins][scenario]") {
  PluginRegistry registry;
  registry.load_directory(PluginRegistry::builtin_directory());
  auto doc = pelletdem::test::minimal_scenario();
  doc["plugins"] = {fs::absolute(fixture("libfixture_good.so")).string()};
  doc["contact"] = {{"model", kGoodName}};
  // Overlapping spheres: Hertz-Mindlin would push them apart, the null model must not.
  doc["particles"]["inline"][1]["position"] = {1.5e-3, 0, 0};

  const auto scenario = pelletdem::load_scenario(doc, ".", registry);
  CHECK(scenario.document.at(nlohmann::json::json_pointer("/contact/params/label")) ==
        "null");  // plugin schema default
  auto sim = pelletdem::build_simulation(scenario, registry);
  REQUIRE(sim);
  CHECK(sim->contact_info.name == kGoodName);
  for (int k = 0; k < 10; ++k) sim->step();
  CHECK(sim->pair_contacts().size() == 1);
  CHECK(sim->particles.velocity[0] == pelletdem::Vec3::Zero());
  CHECK(sim->particles.velocity[1] == pelletdem::Vec3::Zero());

  SECTION("the plugin's parameter schema applies to /contact/params") {
    auto bad = doc;
    bad["contact"]["params"] = {{"lable", "typo"}};
    try {
      (void)pelletdem::load_scenario(bad, ".", registry);
      FAIL("an unknown key in the fixture plugin's params was accepted");
    } catch (const pelletdem::InputError& e) {
      CHECK(e.pointer() == "/contact/params/lable");
      CHECK_THAT(e.rule(), Contains("unknown key"));
    }
  }
}

TEST_CASE("a scenario naming a missing plugin library is an input error at /plugins/0",
          "[plugins][scenario]") {
  PluginRegistry registry;
  registry.load_directory(PluginRegistry::builtin_directory());
  auto doc = pelletdem::test::minimal_scenario();
  doc["plugins"] = {"missing.so"};
  REQUIRE_THROWS_AS(pelletdem::load_scenario(doc, ".", registry), pelletdem::InputError);
  try {
    (void)pelletdem::load_scenario(doc, ".", registry);
  } catch (const pelletdem::InputError& e) {
    CHECK(e.pointer() == "/plugins/0");
    CHECK_THAT(e.rule(), Contains("missing.so") && Contains("not found"));
  }
}
