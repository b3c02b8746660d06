// SPDX-License-Identifier: MIT
// The pelletdem command line: run, validate, plugins.
// Exit codes: 0 success, 2 invalid input, 3 unstable run, 4 plugin or other error.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <pelletdem/error.hpp>
#include <pelletdem/run_driver.hpp>
#include <pelletdem/scenario.hpp>

namespace {

namespace fs = std::filesystem;
using pelletdem::InputError;

constexpr int kExitInput = 2;
constexpr int kExitUnstable = 3;
constexpr int kExitOther = 4;

void print_results(const nlohmann::json& s) {
  std::cout << "scenario          " << s["scenario"].get<std::string>() << "\n"
            << "status            " << s["status"].get<std::string>() << " (" << s["stop_reason"].get<std::string>() << ")\n"
            << "particles         " << s["particles"] << "\n"
            << "contacts at end   " << s["contacts"] << "\n"
            << "steps             " << s["steps"] << "\n"
            << "dt                " << s["dt_s"].get<double>() << " s\n"
            << "simulated time    " << s["simulated_time_s"].get<double>() << " s\n"
            << "wall time         " << s["wall_time_s"].get<double>() << " s\n"
            << "steps/s           " << s["steps_per_second"].get<double>() << "\n";
  for (const auto& g : s["geometry"]) {
    const auto& f = g["reaction_force_N"];
    std::cout << "force on " << g["name"].get<std::string>() << "  (" << f[0].get<double>() << ", "
              << f[1].get<double>() << ", " << f[2].get<double>() << ") N\n";
  }
}

int command_run(const std::string& file, const std::string& out, int threads, bool quiet) {
  pelletdem::PluginRegistry registry;
  registry.load_default_locations();
  for (const auto& f : registry.load_failures()) spdlog::warn("plugin: {}", f);
  const auto scenario = pelletdem::load_scenario_file(file, registry);
  auto sim = pelletdem::build_simulation(scenario, registry);  // all input checks happen before outputs exist
  pelletdem::RunOptions options;
  options.out_dir = out.empty() ? fs::path("out") / scenario.name() : fs::path(out);
  options.threads = threads;
  options.quiet = quiet;
  try {
    const auto summary = pelletdem::run_simulation(scenario, *sim, options);
    print_results(summary);
    std::cout << "outputs in        " << options.out_dir.string() << "\n";
  } catch (const pelletdem::RunError& e) {
    spdlog::error("run stopped: {} (summary in {})", e.what(), (options.out_dir / "summary.json").string());
    return kExitUnstable;
  }
  return 0;
}

int command_validate(const std::string& file) {
  pelletdem::PluginRegistry registry;
  registry.load_default_locations();
  const auto scenario = pelletdem::load_scenario_file(file, registry);
  auto sim = pelletdem::build_simulation(scenario, registry);
  std::cout << file << ": valid (" << sim->particles.size() << " particles, dt = " << sim->dt << " s)\n";
  return 0;
}

int command_plugins(const std::string& schema_name) {
  pelletdem::PluginRegistry registry;
  registry.load_default_locations();
  if (!schema_name.empty()) {
    for (const auto& p : registry.plugins()) {
      if (p.name == schema_name) {
        std::cout << nlohmann::json::parse(p.parameter_schema).dump(2) << "\n";
        return 0;
      }
    }
    std::cerr << "error: no plugin named '" << schema_name << "'\n";
    return kExitInput;
  }
  std::cout << "kind      name                  version  file\n";
  for (const auto& p : registry.plugins()) {
    std::printf("%-9s %-21s %-8s %s\n", pelletdem::to_string(p.kind), p.name.c_str(), p.version.c_str(),
                p.file.string().c_str());
  }
  for (const auto& f : registry.load_failures()) std::cout << "failed:   " << f << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pelletdem: DEM of bonded-particle agglomerates (biomass pellets)"};
  app.require_subcommand(1);
  std::string file, out, schema_name;
  int threads = 1;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "Run a scenario and write its outputs");
  run->add_option("scenario", file, "Scenario JSON file")->required();
  run->add_option("--out", out, "Output directory (default out/<scenario name>)");
  run->add_option("--threads", threads, "Worker threads")->check(CLI::PositiveNumber);
  run->add_flag("--quiet", quiet, "No progress output");
  auto* validate = app.add_subcommand("validate", "Validate a scenario without running it");
  validate->add_option("scenario", file, "Scenario JSON file")->required();
  auto* plugins = app.add_subcommand("plugins", "List loaded plugins");
  plugins->add_option("--schema", schema_name, "Print the parameter schema of the named plugin");
  CLI11_PARSE(app, argc, argv);

  try {
    if (quiet) spdlog::set_level(spdlog::level::warn);
    if (*run) return command_run(file, out, threads, quiet);
    if (*validate) return command_validate(file);
    if (*plugins) return command_plugins(schema_name);
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitInput;
  } catch (const pelletdem::PluginError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitOther;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitOther;
  }
  return 0;
}
