// SPDX-License-Identifier: MIT
// The pelletdem command line: run, validate, plugins.
// Exit codes: 0 success, 2 invalid input, 3 unstable run, 4 plugin or other error, 5 an output
// could not be written, 128 + signal (130 SIGINT, 143 SIGTERM) interrupted.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <pelletdem/build_info.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/interruption.hpp>
#include <pelletdem/measured_curve.hpp>
#include <pelletdem/output_directory.hpp>
#include <pelletdem/packing_csv.hpp>
#include <pelletdem/packing_spec.hpp>
#include <pelletdem/run_driver.hpp>
#include <pelletdem/safe_text.hpp>
#include <pelletdem/scenario.hpp>

#include "analyze_fragments_command.hpp"
#include "bench.hpp"
#include "export_lammps_command.hpp"
#include "log_format.hpp"
#include "model_comparison.hpp"
#include "mpi_session.hpp"
#include "sweep_command.hpp"

namespace {

namespace fs = std::filesystem;
using pelletdem::InputError;

constexpr int kExitInput = 2;
constexpr int kExitUnstable = 3;
constexpr int kExitOther = 4;
constexpr int kExitIo = 5;

void print_results(const nlohmann::json& s) {
  std::cout << "scenario          " << s["scenario"].get<std::string>() << "\n"
            << "status            " << s["status"].get<std::string>() << " ("
            << s["stop_reason"].get<std::string>() << ")\n"
            << "particles         " << s["particles"] << "\n"
            << "contacts at end   " << s["contacts"] << "\n"
            << "steps             " << s["steps"] << "\n"
            << "dt                " << s["dt_s"].get<double>() << " s\n"
            << "simulated time    " << s["simulated_time_s"].get<double>() << " s\n"
            << "wall time         " << s["wall_time_s"].get<double>() << " s\n"
            << "steps/s           " << s["steps_per_second"].get<double>() << "\n";
  if (s.contains("peak_stress_Pa")) {
    std::printf("--- %s compression KPIs ---\n", s["protocol"].get<std::string>().c_str());
    std::printf("peak stress       %.3f MPa (force %.1f N)\n",
                1e-6 * s["peak_stress_Pa"].get<double>(), s["peak_force_N"].get<double>());
    std::printf("strain at peak    %.4f\n", s["strain_at_peak"].get<double>());
    std::printf("Young's modulus   %.1f MPa\n", 1e-6 * s["youngs_modulus_Pa"].get<double>());
    if (s.contains("bonds_initial")) {  // runs without a bond model have no bond KPIs
      const auto& m = s.at("bonds_broken_by_mode");
      std::printf("bonds             %zu initial, CN %.3f\n", s["bonds_initial"].get<std::size_t>(),
                  s["coordination_number"].get<double>());
      std::string by_mode;
      for (const auto& [mode, count] : m.items())
        by_mode +=
            (by_mode.empty() ? "" : ", ") + mode + " " + std::to_string(count.get<std::size_t>());
      std::printf("bonds broken      %zu (%s)\n", s["bonds_broken"].get<std::size_t>(),
                  by_mode.c_str());
    }
  }
  for (const auto& g : s["geometry"]) {
    const auto& f = g["reaction_force_N"];
    std::cout << "force on " << g["name"].get<std::string>() << "  (" << f[0].get<double>() << ", "
              << f[1].get<double>() << ", " << f[2].get<double>() << ") N\n";
  }
}

/// `--checkpoint-every`: a step count ("200000") or wall seconds with an s ("600s").
void parse_checkpoint_every(const std::string& text, pelletdem::RunOptions& options) {
  if (text.empty()) return;
  const bool seconds = text.back() == 's';
  const std::string number = seconds ? text.substr(0, text.size() - 1) : text;
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != number.size() || number.empty() || !(value > 0.0) || !std::isfinite(value) ||
      (!seconds && value != std::floor(value)))
    throw pelletdem::InputError("--checkpoint-every",
                                "expected a positive step count (200000) or wall seconds (600s), "
                                "got '" +
                                    text + "'");
  if (seconds)
    options.checkpoint_every_seconds = value;
  else
    options.checkpoint_every_steps = static_cast<std::uint64_t>(value);
}

int command_run(const std::string& file, const std::string& out, int threads, bool adaptive_threads,
                bool quiet, bool overwrite, const std::string& resume,
                const std::string& checkpoint_every, bool progress_bar,
                const std::string& experiment, const std::string& experiment_pellet) {
  pelletdem::PluginRegistry registry;
  registry.load_default_locations();
  for (const auto& f : registry.load_failures()) spdlog::warn("plugin: {}", f);
  if (!resume.empty() && (!file.empty() || !out.empty() || overwrite))
    throw pelletdem::InputError("--resume",
                                "continues the run in its directory: give no scenario, --out or "
                                "--overwrite with it");
  if (resume.empty() && file.empty())
    throw pelletdem::InputError("scenario", "a scenario file (or --resume DIR) is required");
  // A resumed run reads the scenario its first segment wrote (paths relative to its directory).
  const fs::path scenario_file =
      resume.empty() ? fs::path(file) : fs::path(resume) / "scenario.json";
  if (!resume.empty() && !fs::is_regular_file(scenario_file))
    throw pelletdem::InputError("--resume", "'" + resume + "' holds no scenario.json of a run");
  const auto scenario = pelletdem::load_scenario_file(scenario_file, registry);
  auto run = pelletdem::build_run(scenario,
                                  registry);  // all input checks happen before outputs exist
  if (!experiment_pellet.empty() && experiment.empty())
    throw pelletdem::InputError("--experiment-pellet", "needs --experiment FILE");
  if (!experiment.empty()) run.protocol->set_experiment(experiment, experiment_pellet);
  pelletdem::RunOptions options;
  options.out_dir = !resume.empty() ? fs::path(resume)
                    : out.empty()   ? fs::path("out") / scenario.name()
                                    : fs::path(out);
  options.threads = threads;
  options.adaptive_threads = adaptive_threads;
  options.quiet = quiet;
  options.progress_bar = progress_bar;
  options.overwrite = overwrite;
  options.resume = !resume.empty();
  parse_checkpoint_every(checkpoint_every, options);
  try {
    const auto summary = pelletdem::run_simulation(scenario, run, options);
    print_results(summary);
    std::cout << "outputs in        " << options.out_dir.string() << "\n";
    if (summary["status"] == "interrupted") {
      spdlog::warn(
          "run interrupted by {} at step {}; outputs, summary and checkpoint written (continue "
          "with: pelletdem run --resume {})",
          summary["stop_reason"].get<std::string>(), summary["steps"].dump(),
          options.out_dir.string());
      return 128 + pelletdem::interrupt_signal();
    }
  } catch (const pelletdem::RunError& e) {
    spdlog::error("run stopped: {} (summary in {})", e.what(),
                  (options.out_dir / "summary.json").string());
    return kExitUnstable;
  }
  return 0;
}

int command_validate(const std::string& file) {
  pelletdem::PluginRegistry registry;
  registry.load_default_locations();
  const auto scenario = pelletdem::load_scenario_file(file, registry);
  auto run = pelletdem::build_run(scenario, registry);
  auto& sim = run.simulation;
  const auto plan = pelletdem::check_run_plan(scenario, run);  // as `run` checks it
  std::cout << file << ": valid (" << sim->particles.size() << " particles, dt = " << sim->dt
            << " s, at most " << plan.steps << " steps, " << plan.vtk_frames
            << " VTK frames, about " << std::ceil(plan.memory_bytes / 1048576.0)
            << " MiB memory and " << std::ceil(plan.output_bytes / 1048576.0) << " MiB output)\n";
  return 0;
}

int command_pack(const std::string& file, const std::string& out, bool overwrite) {
  pelletdem::PluginRegistry registry;
  registry.load_default_locations();
  const auto spec = pelletdem::load_packing_spec(file, registry);
  // The three outputs, checked before the (possibly long) generation: never a directory, and
  // never over an existing file unless asked.
  if (!out.empty() && (out.back() == '/' || fs::is_directory(out)))
    throw InputError("--out", "'" + out + "' is a directory; give the packing CSV file's path");
  if (out.empty()) pelletdem::require_safe_name(spec.name, "/name");
  const fs::path csv_path = out.empty() ? fs::path(spec.name + ".csv") : fs::path(out);
  for (const fs::path& f :
       {csv_path, csv_path.parent_path() / (csv_path.stem().string() + "_radius_distribution.csv"),
        csv_path.parent_path() / (csv_path.stem().string() + "_report.json")}) {
    if (fs::exists(fs::symlink_status(f)) && !overwrite)
      throw InputError("--out", "'" + f.string() + "' exists; pass --overwrite to replace it");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto spheres = pelletdem::generate_packing(spec, registry);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const fs::path csv = csv_path;
  if (csv.has_parent_path()) fs::create_directories(csv.parent_path());
  pelletdem::write_packing_csv(csv, spheres);
  auto report =
      pelletdem::packing_report(spheres, spec.container, spec.target_mass, {1.0, 1.1, 1.2, 1.3});
  report["generation_time_s"] = seconds;
  report["seed"] = spec.seed;
  report["model"] = spec.model;
  const fs::path distribution =
      csv.parent_path() / (csv.stem().string() + "_radius_distribution.csv");
  {
    std::ofstream d(distribution);
    d.precision(10);
    d << "radius_m,cumulative_mass_fraction\n";
    for (const auto& [r, f] : pelletdem::cumulative_mass_fractions(spheres))
      d << r << ',' << f << '\n';
    d.flush();
    if (!d) throw pelletdem::IoError(distribution.string());
  }
  const fs::path json = csv.parent_path() / (csv.stem().string() + "_report.json");
  {
    std::ofstream j(json);
    j << report.dump(2) << "\n";
    j.flush();
    if (!j) throw pelletdem::IoError(json.string());
  }
  std::printf("packing           %s (%s, seed %llu)\n", spec.name.c_str(), spec.model.c_str(),
              static_cast<unsigned long long>(spec.seed));
  std::printf("spheres           %zu\n", spheres.size());
  std::printf("radius range      %.4g - %.4g mm\n", 1e3 * report["min_radius_m"].get<double>(),
              1e3 * report["max_radius_m"].get<double>());
  std::printf("solid volume      %.5g mm^3\n", 1e9 * report["solid_volume_m3"].get<double>());
  if (report.contains("porosity"))
    std::printf("porosity          %.2f %%\n", 100.0 * report["porosity"].get<double>());
  if (report.contains("particle_density_kg_m3")) {
    std::printf("density           %.1f kg/m^3 (for %.4g g)\n",
                report["particle_density_kg_m3"].get<double>(),
                1e3 * report["target_mass_kg"].get<double>());
  }
  for (const auto& c : report["coordination"]) {
    std::printf("CN at CRM %.2f    %.3f (%zu bonds)\n",
                c["contact_radius_multiplier"].get<double>(),
                c["coordination_number"].get<double>(), c["bonds"].get<std::size_t>());
  }
  std::printf("generation time   %.2f s\n", seconds);
  std::printf("wrote             %s, %s, %s\n", csv.string().c_str(), distribution.string().c_str(),
              json.string().c_str());
  return 0;
}

int command_analyze(const std::string& file, const std::string& protocol, double diameter,
                    double length, bool overwrite) {
  if (!(diameter > 0.0))
    throw InputError("--diameter", "is required: the specimen diameter in m (e.g. 6e-3)");
  if (!(length > 0.0))
    throw InputError("--length", "is required: the specimen length in m (e.g. 20e-3)");
  pelletdem::SpecimenGeometry g{protocol == "diametrical", diameter, length};
  const auto curve = pelletdem::read_measured_curve(file, g);
  const auto a = pelletdem::analyze_curve(curve);
  for (double v : {a.peak_stress, a.strain_at_peak, a.youngs_modulus}) {
    if (!std::isfinite(v)) throw InputError(file, "the analysis gave a non-finite KPI");
  }
  if (!(a.youngs_modulus > 0.0)) {
    throw InputError(file,
                     "no modulus: no window of the curve before the peak has enough points "
                     "(sample more densely)");
  }
  auto kpis = a.to_json();
  kpis["protocol"] = protocol;
  kpis["samples"] = curve.size();
  const fs::path out = fs::path(file).replace_extension("").string() + "_kpis.json";
  if (fs::exists(fs::symlink_status(out)) && !overwrite)
    throw InputError("--overwrite",
                     "'" + out.string() + "' exists; pass --overwrite to replace it");
  pelletdem::write_json_atomically(out, kpis);  // a link at `out` is replaced, not followed
  std::printf("samples           %zu\n", curve.size());
  std::printf("peak stress       %.3f MPa\n", 1e-6 * a.peak_stress);
  std::printf("strain at peak    %.4f\n", a.strain_at_peak);
  std::printf("Young's modulus   %.1f MPa (window %.2f-%.2f of peak, R^2 %.4f)\n",
              1e-6 * a.youngs_modulus, a.window_start, a.window_end, a.modulus_r2);
  std::printf("secant 20-50 %%    %.1f MPa\n", 1e-6 * a.secant_modulus);
  std::printf("wrote             %s\n", out.string().c_str());
  return 0;
}

int command_compare(const std::string& file, const std::string& out, bool overwrite) {
  pelletdem::PluginRegistry registry;
  registry.load_default_locations();
  std::ifstream in(file);
  if (!in) throw InputError("/", "cannot open " + file);
  nlohmann::json suite;
  try {
    suite = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("/", std::string("not valid JSON: ") + e.what());
  }
  for (const char* key : {"reference", "models", "cases"}) {
    if (!suite.contains(key)) throw InputError(std::string("/") + key, "is required");
  }
  const fs::path base = fs::absolute(file).parent_path();
  for (const auto& p : suite.value("plugins", nlohmann::json::array()))
    registry.load_file(base / p.get<std::string>());
  const fs::path dir = out.empty() ? fs::path("out/comparison") : fs::path(out);
  pelletdem::OutputDirectory out_dir(dir, overwrite);  // refused before the suite runs
  const auto rows = pelletdem::run_comparison(suite, registry);
  pelletdem::write_comparison(rows, out_dir);
  out_dir.finalize();
  std::ifstream md(dir / "comparison.md");
  std::cout << md.rdbuf();
  std::size_t failed = 0;
  for (const auto& r : rows) failed += r.verdict != "pass" && r.verdict != "info";
  std::cout << "\n"
            << rows.size() - failed << " rows passed or informational, " << failed
            << " not passed; tables in " << dir.string() << "\n";
  if (rows.empty()) {
    std::cerr << "error: the suite ran no case\n";
    return kExitUnstable;
  }
  // A row that failed its tolerance or could not run fails the command; "no break" and "info"
  // rows record what a model cannot do, as the suite intends.
  std::size_t broken = 0;
  for (const auto& r : rows) broken += r.verdict.rfind("fail", 0) == 0 || r.verdict == "error";
  if (broken > 0)
    std::cerr << "error: " << broken << " rows failed their tolerance or did not run\n";
  return broken > 0 ? kExitUnstable : 0;
}

int command_plugins(const std::string& schema_name, bool schema_requested) {
  pelletdem::PluginRegistry registry;
  registry.load_default_locations();
  if (schema_requested) {
    if (schema_name.empty())
      throw InputError("--schema", "needs a plugin name (see `pelletdem plugins`)");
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
    std::printf("%-9s %-21s %-8s %s\n", pelletdem::to_string(p.kind), p.name.c_str(),
                p.version.c_str(), p.file.string().c_str());
  }
  for (const auto& f : registry.load_failures()) std::cout << "failed:   " << f << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  pelletdem::cli::MpiSession mpi_session(&argc, &argv);
  pelletdem::cli::set_mpi(&mpi_session);
  CLI::App app{"pelletdem: DEM of bonded-particle agglomerates (biomass pellets)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pelletdem ") + pelletdem::version() + " (commit " +
                                        pelletdem::source_commit() + ")");
  std::string file, out, schema_name;
  std::string log_format = "text";
  app.add_option("--log-format", log_format,
                 "text: human lines, and a progress bar redrawn in place when stdout is a "
                 "terminal; json: one JSON object per line (time, level, message) for batch "
                 "systems, never a bar")
      ->capture_default_str()
      ->check(CLI::IsMember({"text", "json"}));
  app.fallthrough();  // --log-format also after the command
  int threads = 1;
  bool quiet = false;
  bool overwrite = false;
  auto* run = app.add_subcommand("run", "Run a scenario and write its outputs");
  std::string resume, checkpoint_every;
  run->add_option("scenario", file, "Scenario JSON file (none with --resume)");
  run->add_option("--resume", resume,
                  "Continue the interrupted run in this directory from its checkpoint.bin");
  run->add_option("--checkpoint-every", checkpoint_every,
                  "Write checkpoint.bin every N steps (200000) or wall seconds (600s); an "
                  "interrupted run always writes one");
  run->add_option("--out", out, "Output directory (default out/<scenario name>)");
  run->add_option("--threads", threads,
                  "Worker threads, at most. Default 1, not all cores: results are bit-identical "
                  "for any count (docs/performance.md)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  std::string thread_policy = "adaptive";
  run->add_option("--thread-policy", thread_policy,
                  "adaptive: time --threads against one thread every 20 s and step with the "
                  "faster (a machine busy with other work); fixed: always --threads")
      ->capture_default_str()
      ->check(CLI::IsMember({"adaptive", "fixed"}));
  run->add_flag("--quiet", quiet, "No progress output");
  std::string experiment, experiment_pellet;
  run->add_option("--experiment", experiment,
                  "Draw an experiment on stress_strain.png/.svg: a measured curve CSV "
                  "(displacement_m,force_N; converted with the protocol's pellet size) or a JSON "
                  "of Table 4 KPIs (one entry, or data/paper_tables.json with "
                  "--experiment-pellet); the summary gets the z-scores");
  run->add_option("--experiment-pellet", experiment_pellet,
                  "The pellet code (TMW, …) in a --experiment file of several pellets");
  run->add_flag("--overwrite", overwrite,
                "Replace the outputs of an earlier run in the output directory (only the files "
                "that run wrote; a directory holding other files is always refused)");
  auto* validate = app.add_subcommand("validate", "Validate a scenario without running it");
  validate->add_option("scenario", file, "Scenario JSON file")->required();
  auto* pack =
      app.add_subcommand("pack", "Generate a packing and write it as CSV with its statistics");
  pack->add_option("spec", file, "Packing specification or scenario JSON file")->required();
  pack->add_option("--out", out, "Output CSV file (default <name>.csv)");
  bool pack_overwrite = false;
  pack->add_flag("--overwrite", pack_overwrite, "Replace existing output files");
  auto* analyze = app.add_subcommand(
      "analyze", "KPIs of a measured force-displacement curve (CSV: displacement_m, force_N)");
  std::string protocol = "uniaxial";
  double diameter = 0.0, length = 0.0;  // required: no pellet size is assumed
  analyze->add_option("curve", file, "CSV file")->required();
  analyze->add_option("--protocol", protocol, "uniaxial or diametrical")
      ->check(CLI::IsMember({"uniaxial", "diametrical"}));
  // A length in m: a finite number > 0, said plainly when it is not.
  const CLI::Validator positive_length(
      [](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        return end != text.c_str() && *end == '\0' && std::isfinite(v) && v > 0.0
                   ? std::string()
                   : "must be a length in m greater than 0, not '" + text + "'";
      },
      "METRES");
  analyze->add_option("--diameter", diameter, "Specimen diameter, m (required)")
      ->check(positive_length);
  analyze->add_option("--length", length, "Specimen length, m (required)")->check(positive_length);
  bool analyze_overwrite = false;
  analyze->add_flag("--overwrite", analyze_overwrite, "Replace an existing <curve>_kpis.json");
  auto* fragments = app.add_subcommand("analyze-fragments",
                                       "Fragments and fines of a finished run from its VTK frames "
                                       "(the last, or at --time/--strain)");
  pelletdem::cli::AnalyzeFragmentsOptions fragment_options;
  fragments->add_option("run_dir", fragment_options.run_dir, "Run output directory")->required();
  fragments->add_option("--time", fragment_options.time, "Frame nearest this time, s");
  fragments->add_option("--strain", fragment_options.strain,
                        "Frame nearest the first curve sample at this strain (compression runs)");
  fragments
      ->add_option("--sieve", fragment_options.sieve,
                   "Fines sieve, m (default: the run's /analysis/fines_sieve, else 3.15e-3)")
      ->check(positive_length);
  fragments->add_option("--csv", fragment_options.csv,
                        "Write the fragment table here, and its cumulative plot beside it (.png)");
  fragments->add_flag("--overwrite", fragment_options.overwrite,
                      "Replace existing --csv/.png files");
  auto* compare = app.add_subcommand(
      "compare", "Run the model-comparison suite and write Markdown and CSV tables");
  compare->add_option("suite", file, "Suite JSON file")->required();
  compare->add_option("--out", out, "Output directory (default out/comparison)");
  bool compare_overwrite = false;
  compare->add_flag("--overwrite", compare_overwrite,
                    "Replace the tables of an earlier comparison in --out (never other files)");
  auto* bench = app.add_subcommand(
      "bench",
      "Benchmark the fixed workloads (a: 7965 bonded, b: 961 bonded, c: 8000 unbonded; d: a "
      "LAMMPS data file's pellet with its own bonds, --packing; e: a bed of --pellets 961-sphere "
      "pellets)");
  pelletdem::cli::BenchOptions bench_options;
  bench->add_option("--threads", bench_options.threads, "Worker threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  bench->add_option("--steps", bench_options.steps, "Timed steps per repeat")
      ->check(CLI::Range(1, 100000000));
  bench->add_option("--repeats", bench_options.repeats, "Repeats (median reported)")
      ->check(CLI::Range(1, 1000));
  bench->add_option("--workloads", bench_options.workloads, "Workloads to run");
  bench->add_option("--scenarios", bench_options.scenarios, "Directory of the paper scenarios");
  bench->add_option("--json", bench_options.json, "Write the results as JSON");
  bench->add_option("--packing", bench_options.packing,
                    "Workload d: a LAMMPS data file (atom_style bpm/sphere with a Bonds section)");
  bench
      ->add_option("--pellets", bench_options.pellets,
                   "Workload e: copies of the 961-sphere pellet in the bed")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  bench
      ->add_option("--length-unit-m", bench_options.length_unit_m,
                   "Workload d: metres per length unit of the --packing file (1: units si)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  pelletdem::cli::SweepOptions sweep_options;
  auto* sweep = app.add_subcommand(
      "sweep", "Run a parameter sweep (a base scenario over a design and realisation seeds)");
  auto* calibrate = app.add_subcommand(
      "calibrate", "Calibrate scenario parameters to experimental KPIs (screening, then NLopt)");
  for (auto* sub : {sweep, calibrate}) {
    sub->add_option(sub == sweep ? "sweep" : "calibration", sweep_options.file,
                    sub == sweep ? "Sweep JSON file" : "Calibration JSON file")
        ->required();
    sub->add_option("--out", sweep_options.out, "Output directory (default out/<name>)");
    sub->add_option("--jobs", sweep_options.jobs, "Runs at once (ignored under mpirun: one a rank)")
        ->capture_default_str()
        ->check(CLI::Range(1, 1024));
    sub->add_option("--threads", sweep_options.threads, "Threads per run")
        ->capture_default_str()
        ->check(CLI::Range(1, 1024));
    sub->add_flag("--quiet", sweep_options.quiet, "No progress output");
    sub->add_option("--reuse", sweep_options.reuse,
                    "Earlier sweep or calibration directory whose identical finished runs are "
                    "copied instead of run again (repeatable)");
  }
  auto* export_lammps = app.add_subcommand(
      "export-lammps",
      "Write the scenario's spheres and t = 0 bonds as a LAMMPS bpm/sphere data file");
  bool export_overwrite = false;
  export_lammps->add_option("scenario", file, "Scenario JSON")->required();
  export_lammps->add_option("--out", out, "The data file to write")->required();
  export_lammps->add_flag("--overwrite", export_overwrite, "Replace an existing --out");
  auto* plugins = app.add_subcommand("plugins", "List loaded plugins");
  plugins->add_option("--schema", schema_name, "Print the parameter schema of the named plugin");
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "error: unknown command '" << argv[1] << "' (commands: " << names << ")\n";
      return kExitInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error is invalid input (exit code 2).
    return app.exit(e) == 0 ? 0 : kExitInput;
  }

  if (*run || *sweep || *calibrate) pelletdem::install_interrupt_handlers();
  const auto dispatch = [&]() -> int {
    if (quiet || sweep_options.quiet) spdlog::set_level(spdlog::level::warn);
    pelletdem::cli::set_log_format(log_format);
    if (*run)
      return command_run(file, out, threads, thread_policy == "adaptive", quiet, overwrite, resume,
                         checkpoint_every, log_format == "text" && ::isatty(STDOUT_FILENO) == 1,
                         experiment, experiment_pellet);
    if (*validate) return command_validate(file);
    if (*pack) return command_pack(file, out, pack_overwrite);
    if (*compare) return command_compare(file, out, compare_overwrite);
    if (*bench) return pelletdem::cli::run_bench(bench_options);
    if (*analyze) return command_analyze(file, protocol, diameter, length, analyze_overwrite);
    if (*fragments) return pelletdem::cli::analyze_fragments_command(fragment_options);
    if (*export_lammps) return pelletdem::cli::export_lammps_command(file, out, export_overwrite);
    if (*plugins) return command_plugins(schema_name, plugins->count("--schema") > 0);
    if (*sweep) return pelletdem::cli::run_sweep(sweep_options);
    if (*calibrate) return pelletdem::cli::run_calibrate(sweep_options);
    return 0;
  };
  int code = 0;
  try {
    code = dispatch();
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    code = kExitInput;
  } catch (const pelletdem::IoError& e) {
    std::cerr << "error: " << e.what() << "\n";
    code = kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    code = kExitOther;
  }
  // An error on one MPI rank must not leave the others waiting in a collective.
  if (code != 0 && mpi_session.active() && mpi_session.size() > 1) mpi_session.abort(code);
  return code;
}
