// SPDX-License-Identifier: MIT
#include "sweep_command.hpp"

#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>
#include <pelletdem/calibration.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/interruption.hpp>
#include <pelletdem/sweep.hpp>

#include "mpi_session.hpp"

namespace pelletdem::cli {
namespace {

namespace fs = std::filesystem;

}  // namespace

/// Claims `dir` on rank 0 and tells every rank whether that worked (an InputError on all ranks
/// otherwise, so none waits for the others).
void claim_on_rank0(const fs::path& dir, const std::string& kind) {
  std::string error;
  if (mpi().rank() == 0) {
    try {
      claim_sweep_directory(dir, kind);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (mpi().sum(error.empty() ? 0 : 1) != 0) {
    if (mpi().rank() == 0) throw InputError("--out", error.substr(error.find(": ") + 2));
    throw InputError("--out", "refused on rank 0");
  }
}

SweepExecution make_execution(const fs::path& out_dir, const SweepOptions& o) {
  SweepExecution ex;
  // The kernel resolves this in the child to the file this process runs, even if the installed
  // binary is replaced or removed during a long sweep.
  ex.executable = "/proc/self/exe";
  ex.out_dir = out_dir;
  ex.jobs = mpi().active() ? 1 : o.jobs;
  ex.threads = o.threads;
  ex.quiet = o.quiet || mpi().rank() != 0;
  if (mpi().active()) ex.next = [] { return std::optional<std::size_t>(mpi().take_next()); };
  return ex;
}

/// The --reuse directories, checked: each an earlier sweep or calibration, not --out itself.
std::vector<fs::path> reuse_directories(const SweepOptions& o, const fs::path& out_dir) {
  std::vector<fs::path> dirs;
  for (const auto& r : o.reuse) {
    const fs::path dir = r;
    if (!fs::is_regular_file(dir / "pelletdem_sweep.manifest") &&
        !fs::is_regular_file(dir / "pelletdem_calibration.manifest"))
      throw InputError("--reuse", "'" + r + "' is not a sweep or calibration directory");
    std::error_code ec;
    if (fs::equivalent(dir, out_dir, ec))
      throw InputError("--reuse", "'" + r + "' is the output directory itself");
    dirs.push_back(dir);
  }
  return dirs;
}

std::vector<RunOutcome> execute_everywhere(const std::vector<SweepRun>& runs,
                                           const SweepExecution& ex,
                                           const std::vector<fs::path>& reuse) {
  // Rank 0 copies the reusable runs before any rank takes one.
  if (mpi().rank() == 0 && !reuse.empty()) {
    const std::size_t n = reuse_finished_runs(runs, ex.out_dir, reuse);
    if (!ex.quiet) std::cerr << "reused " << n << " finished runs of earlier directories\n";
  }
  mpi().sum(0);
  mpi().open_counter();
  auto outcomes = execute_sweep(runs, ex);
  mpi().close_counter();  // a barrier: every rank's runs are on disk
  if (mpi().active()) {
    // Every rank continues from rank 0's reading of the results (a calibration's optimiser runs
    // on every rank and must take the same path on each).
    std::string text;
    if (mpi().rank() == 0) {
      nlohmann::json all = nlohmann::json::array();
      for (const auto& r : runs) {
        const RunOutcome o = read_outcome(ex.out_dir, r);
        all.push_back({{"status", o.status},
                       {"stop_reason", o.stop_reason},
                       {"error", o.error},
                       {"summary", o.summary}});
      }
      text = all.dump();
    }
    mpi().broadcast(text);
    const auto all = nlohmann::json::parse(text);
    outcomes.clear();
    for (const auto& j : all) {
      RunOutcome o;
      o.status = j["status"];
      o.stop_reason = j["stop_reason"];
      o.error = j["error"];
      o.summary = j["summary"];
      outcomes.push_back(std::move(o));
    }
  }
  return outcomes;
}

int run_sweep(const SweepOptions& o) {
  PluginRegistry registry;
  registry.load_default_locations();
  const SweepSpec spec = load_sweep_file(o.file, registry);
  const auto runs = expand_sweep(spec, registry);  // every variant validated before any runs
  const fs::path dir = o.out.empty() ? fs::path("out") / spec.name : fs::path(o.out);
  const auto reuse = reuse_directories(o, dir);
  claim_on_rank0(dir, "sweep");
  if (mpi().rank() == 0) {
    std::ofstream(dir / "sweep.json") << spec.document.dump(2) << '\n';
    if (!o.quiet)
      spdlog::info("sweep {}: {} points × {} realisations = {} runs into {}{}", spec.name,
                   spec.points.size(), runs.size() / std::max<std::size_t>(1, spec.points.size()),
                   runs.size(), dir.string(),
                   mpi().active() ? " on " + std::to_string(mpi().size()) + " MPI ranks" : "");
  }
  const auto outcomes = execute_everywhere(runs, make_execution(dir, o), reuse);
  if (mpi().rank() != 0) return 0;
  write_sweep_tables(dir, "Sweep " + spec.name, spec.parameters, runs, outcomes);
  std::size_t unfinished = 0;
  for (const auto& out : outcomes) unfinished += !out.finished();
  std::cout << "sweep             " << spec.name << "\n"
            << "runs              " << runs.size() << " (" << runs.size() - unfinished
            << " finished, " << unfinished << " not)\n"
            << "tables            " << (dir / "sweep.csv").string() << ", "
            << (dir / "sweep.md").string() << "\n";
  if (const int signal = interrupt_signal()) {
    spdlog::warn("sweep interrupted by {}: {} of {} runs finished; run it again to continue",
                 signal_name(signal), runs.size() - unfinished, runs.size());
    return 128 + signal;
  }
  if (unfinished > 0) {
    spdlog::error("{} of {} runs did not finish (status and error per run in sweep.csv)",
                  unfinished, runs.size());
    return 3;
  }
  return 0;
}

namespace {
/// Thrown out of the optimiser when SIGINT/SIGTERM arrived during an evaluation's runs: the
/// calibration stops there (no calibration.json) instead of scoring unfinished runs.
struct CalibrationInterrupted {
  int signal;
};
}  // namespace

int run_calibrate(const SweepOptions& o) {
  PluginRegistry registry;
  registry.load_default_locations();
  const CalibrationSpec spec = load_calibration_file(o.file, registry);
  const fs::path dir = o.out.empty() ? fs::path("out") / spec.name : fs::path(o.out);
  const auto reuse = reuse_directories(o, dir);
  claim_on_rank0(dir, "calibration");
  if (mpi().rank() == 0)
    std::ofstream(dir / "calibration_input.json") << spec.document.dump(2) << '\n';
  const SweepExecution ex = make_execution(dir, o);
  SweepExecution batch = ex;
  batch.quiet = true;  // one progress line per evaluation instead
  CalibrationContext context;
  context.out_dir = dir;
  context.write_outputs = mpi().rank() == 0;
  context.quiet = o.quiet;
  context.execute = [&](const std::vector<SweepRun>& runs) {
    auto outcomes = execute_everywhere(runs, batch, reuse);
    if (const int signal = interrupt_signal()) throw CalibrationInterrupted{signal};
    return outcomes;
  };
  CalibrationResult result;
  try {
    result = run_calibration(spec, registry, context);
  } catch (const CalibrationInterrupted& e) {
    spdlog::warn(
        "calibration interrupted by {}: no calibration.json; run it again with the same --out to "
        "continue (finished runs are reused)",
        signal_name(e.signal));
    return 128 + e.signal;
  }
  if (mpi().rank() != 0) return 0;
  const auto& c = result.calibration;
  std::cout << "calibration       " << spec.name << "\n"
            << "evaluations       " << c["evaluations"] << " (" << c["runs"] << " runs, "
            << c["wall_time_s"].get<double>() << " s)\n"
            << "best              #" << c["best_evaluation"] << ": J = " << c["objective"]
            << ", max |z| = " << c["max_abs_z"] << "\n"
            << "parameters        " << c["parameter_values"].dump() << "\n"
            << "within 1 sigma    " << (c["every_kpi_within_1_sigma"].get<bool>() ? "yes" : "no")
            << "\n"
            << "outputs in        " << dir.string() << "\n";
  return 0;
}

}  // namespace pelletdem::cli
