// SPDX-License-Identifier: MIT
// Bounded resources (docs: README "Scenario files", /limits): a run whose plan is absurd is
// refused before it starts, naming the limit, and validate and run share the check.
#include <catch2/catch.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/run_driver.hpp>
#include <pelletdem/scenario.hpp>

#include "test_support.hpp"

using namespace pelletdem;

namespace {

RunPlan plan_of(const nlohmann::json& doc) {
  const auto scenario = load_scenario(doc, ".", test::builtin_registry());
  const auto run = build_run(scenario, test::builtin_registry());
  return check_run_plan(scenario, run);
}

std::string refusal(const nlohmann::json& doc) {
  try {
    plan_of(doc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

}  // namespace

TEST_CASE("The run plan: steps, frames, memory and output, within the limits", "[limits]") {
  auto doc = test::minimal_scenario();  // two spheres, 10 steps
  doc["output"] = {{"vtk_frames", 5}, {"force_samples", 1000}};
  const RunPlan plan = plan_of(doc);
  CHECK(plan.steps == 10.0);
  CHECK(plan.vtk_frames == 5);
  CHECK(plan.memory_bytes == Approx(2 * 1600.0));
  CHECK(plan.output_bytes == Approx(5 * 2 * 250.0 + 10 * 200.0));  // frames; rows (≤ steps)
}

TEST_CASE("Absurd plans are refused with the /limits pointer", "[limits][errors]") {
  auto doc = test::minimal_scenario();
  SECTION("an end time of 1e300 s") {
    doc["stop"] = {{"end_time", 1e300}};
    const auto e = refusal(doc);
    CHECK_THAT(e, Catch::StartsWith("/limits/max_steps: the run plans "));
    CHECK_THAT(e, Catch::Contains("more than the limit 1e+10"));
  }
  SECTION("a limit the user lowered") {
    doc["stop"] = {{"max_steps", 1000}};
    doc["limits"] = {{"max_steps", 999}};
    CHECK_THAT(refusal(doc), Catch::StartsWith("/limits/max_steps"));
    doc["limits"] = {{"max_steps", 1000}};
    CHECK(plan_of(doc).steps == 1000.0);
  }
  SECTION("particles, memory and output") {
    doc["limits"] = {{"max_particles", 1}};
    CHECK_THAT(refusal(doc), Catch::StartsWith("/limits/max_particles: the run plans 2 particles"));
    doc["limits"] = {{"max_memory", 1000}};
    CHECK_THAT(refusal(doc), Catch::StartsWith("/limits/max_memory"));
    doc["limits"] = {{"max_output", 1000}};
    doc["output"] = {{"vtk_frames", 10}};
    CHECK_THAT(refusal(doc), Catch::StartsWith("/limits/max_output"));
  }
  SECTION("a bad limit is a schema error") {
    doc["limits"] = {{"max_steps", -1}};
    CHECK_THAT(refusal(doc), Catch::StartsWith("/limits/max_steps"));
    doc["limits"] = {{"max_stpes", 1}};
    CHECK_THAT(refusal(doc), Catch::Contains("max_stpes"));
  }
}
