// SPDX-License-Identifier: MIT
// The combined stability limit of bonds and contacts on the same particles (docs/theory.md §1.3):
// a fixed step that passes the bond and the per-contact checks one by one, but not both together,
// is stopped with an error naming the limit; a step below it runs and reproduces the converged
// automatic step's peak stress.
#include <catch2/catch.hpp>
#include <filesystem>

#include "pelletdem/error.hpp"
#include "pelletdem/json_file.hpp"
#include "pelletdem/run_driver.hpp"
#include "pelletdem/scenario.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
const fs::path kFixtures = fs::path(PELLETDEM_SOURCE_DIR) / "tests" / "fixtures" / "sweep";

Json run_with_step(const Json& time_step, const std::string& name) {
  Json doc = pelletdem::read_json_file(kFixtures / "small_pellet_uniaxial.json");
  doc["stop"] = {{"max_wall_time", 3600}};  // no wall-time stop: slow (sanitizer) builds too
  doc["time_step"] = time_step;
  auto& registry = pelletdem::test::builtin_registry();
  const auto scenario = pelletdem::load_scenario(doc, kFixtures, registry);
  auto run = pelletdem::build_run(scenario, registry);
  pelletdem::RunOptions options;
  options.out_dir = pelletdem::test::scratch_dir("pelletdem_combined_dt_" + name);
  options.quiet = true;
  options.overwrite = true;
  try {
    return pelletdem::run_simulation(scenario, run, options);
  } catch (const pelletdem::RunError& e) {
    return Json{{"status", "unstable"}, {"cause", e.cause()}, {"step", e.step()}};
  }
}

}  // namespace

TEST_CASE("a fixed step above the combined bond and contact limit is stopped, one below runs",
          "[timestep]") {
  const Json automatic = run_with_step({{"mode", "auto"}}, "auto");
  REQUIRE(automatic["status"] == "failure");
  const double bond = automatic["bonds"]["dt_bond_limit_s"].get<double>();
  const double contact = automatic["dt_contact_limit_s"].get<double>();
  const double combined = automatic["dt_combined_limit_s"].get<double>();
  // The network limit is below each part's own, and the combination below both.
  CHECK(combined < contact);
  CHECK(combined < bond);
  CHECK(combined <= 1.0 / std::sqrt(1.0 / (bond * bond) + 1.0 / (contact * contact)) * (1 + 1e-12));

  // 0.93 of the per-contact limit (and 0.46 of the bond limit) passed both checks alone and gave
  // a peak stress 23 % low (7.95 against 10.37 MPa); it is now stopped as it crosses the limit.
  const double between = 0.93 * contact;
  REQUIRE(between > combined);
  const Json refused = run_with_step({{"mode", "fixed"}, {"value", between}}, "above");
  CHECK(refused["status"] == "unstable");
  CHECK_THAT(refused["cause"].get<std::string>(),
             Catch::Contains("exceeds the combined stability limit"));
  CHECK(refused["step"].get<std::uint64_t>() > 0);

  // Below the combined limit the fixed step runs to failure with the converged peak stress
  // (the automatic run's, to 3 %).
  const Json below = run_with_step({{"mode", "fixed"}, {"value", 0.9 * combined}}, "below");
  REQUIRE(below["status"] == "failure");
  CHECK(below["peak_stress_Pa"].get<double>() ==
        Approx(automatic["peak_stress_Pa"].get<double>()).epsilon(0.03));
}
