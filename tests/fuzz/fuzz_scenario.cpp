// SPDX-License-Identifier: MIT
// Fuzz target: scenario JSON → strict parse → schema and plugin validation → typed definition →
// cross-field checks; small inline scenarios are also built (every check `validate` runs).
#include <cstddef>
#include <cstdint>
#include <pelletdem/error.hpp>
#include <pelletdem/json_file.hpp>
#include <pelletdem/plugin_registry.hpp>
#include <pelletdem/run_driver.hpp>
#include <pelletdem/scenario.hpp>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pelletdem::PluginRegistry& registry = *[] {
    auto* r = new pelletdem::PluginRegistry();  // kept to the end of the process
    r->load_default_locations();
    return r;
  }();
  try {
    const auto doc = pelletdem::parse_json_strict(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    const auto scenario = pelletdem::load_scenario(doc, ".", registry);
    const auto* inline_particles = scenario.definition.particles.inline_particles();
    if (inline_particles && inline_particles->size() <= 64) {
      auto run = pelletdem::build_run(scenario, registry);
      (void)pelletdem::check_run_plan(scenario, run);
    }
  } catch (const pelletdem::InputError&) {
  }
  return 0;
}
