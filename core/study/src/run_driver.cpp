// SPDX-License-Identifier: MIT
#include "pelletdem/run_driver.hpp"

#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <utility>

#include "pelletdem/build_info.hpp"
#include "pelletdem/checkpoint_file.hpp"
#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"
#include "pelletdem/fragments.hpp"
#include "pelletdem/interruption.hpp"
#include "pelletdem/output_cadence.hpp"
#include "pelletdem/output_directory.hpp"
#include "pelletdem/progress_display.hpp"
#include "pelletdem/safe_text.hpp"
#include "pelletdem/thread_governor.hpp"
#include "pelletdem/timestep.hpp"
#include "pelletdem/vtk_writer.hpp"

namespace pelletdem {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

Json vec_json(const Vec3& v) {
  return Json::array({v.x(), v.y(), v.z()});
}

/// The fraction of the run's stop criteria reached.
double stop_fraction(const StopDefinition& stop, const Simulation& s) {
  return std::max(s.time() / stop.end_time, static_cast<double>(s.steps()) / stop.max_steps);
}

class ForceSeries {
 public:
  ForceSeries(const fs::path& file, const Simulation& sim) : file_(file.string()), out_(file) {
    out_.precision(12);
    const std::string header = header_of(sim);
    header_lines_ = line_count(header);
    out_ << header;
  }
  /// A resumed run (`sim` restored): the file cut back to `size` bytes (its length at the
  /// checkpoint, when it held the header and `rows` rows, the last at `last_step`), then
  /// continued.
  ForceSeries(const fs::path& file, const Simulation& sim, std::uint64_t size, std::uint64_t rows,
              std::uint64_t last_step)
      : file_(file.string()), last_step_(last_step) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) < size)
      throw InputError("--resume", "'" + file_ + "' is shorter than at the checkpoint");
    fs::resize_file(file, size, ec);
    if (ec) throw IoError(file_);
    // A quoted geometry name may hold line breaks: the header's own line count.
    header_lines_ = line_count(header_of(sim));
    std::ifstream in(file, std::ios::binary);
    std::uint64_t lines = 0;
    for (char c; in.get(c);) lines += c == '\n' ? 1 : 0;
    if (lines != rows + header_lines_)  // thinned after the checkpoint (ThinningCadence)
      throw InputError("--resume", "'" + file_ + "' no longer holds the rows of the checkpoint");
    out_.open(file, std::ios::app);
    out_.precision(12);
    if (!out_) throw IoError(file_);
  }
  /// Bytes written so far (flushed).
  std::uint64_t size() {
    flush();
    std::error_code ec;
    const auto n = fs::file_size(file_, ec);
    if (ec) throw IoError(file_);
    return n;
  }
  static std::string header_of(const Simulation& sim) {
    std::string h = "time_s,step";
    for (const auto& g : sim.geometry) {
      for (const char* column : {"_fx_N", "_fy_N", "_fz_N", "_max_overlap_m", "_position_x_m",
                                 "_position_y_m", "_position_z_m", "_contacts"}) {
        h += ',';
        h += csv_field(g.name + column);
      }
    }
    h += '\n';
    return h;
  }
  static std::uint64_t line_count(const std::string& text) {
    return static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n'));
  }
  void write(const Simulation& sim) {
    last_step_ = sim.steps();
    out_ << sim.time() << ',' << sim.steps();
    for (const auto& g : sim.geometry) {
      const Vec3 a = g.anchor();
      out_ << ',' << g.reaction_force.x() << ',' << g.reaction_force.y() << ','
           << g.reaction_force.z() << ',' << g.max_overlap << ',' << a.x() << ',' << a.y() << ','
           << a.z() << ',' << g.contacts;
    }
    out_ << '\n';
    flush();  // every row whole on disk as it is written
  }
  void flush() {
    out_.flush();
    if (!out_) throw IoError(file_);
  }
  /// The step of the last row written by this series (none yet: the largest count).
  std::uint64_t last_step() const { return last_step_; }
  /// Keeps the header and the even rows (0, 2, 4, …; ThinningCadence), through
  /// `<file>.tmp` and a rename.
  void drop_odd_rows() {
    flush();
    out_.close();
    const std::string tmp = file_ + ".tmp";
    {
      std::ifstream in(file_);
      std::ofstream kept(tmp);
      std::string line;
      for (std::uint64_t h = 0; h < header_lines_ && std::getline(in, line); ++h)
        kept << line << '\n';
      for (std::uint64_t k = 0; std::getline(in, line); ++k)
        if (k % 2 == 0) kept << line << '\n';
      kept.flush();
      if (!in.eof() || !kept) throw IoError(tmp);
    }
    std::error_code ec;
    fs::rename(tmp, file_, ec);
    if (ec) throw IoError(file_);
    out_.open(file_, std::ios::app);
    if (!out_) throw IoError(file_);
  }

 private:
  std::string file_;
  std::ofstream out_;
  std::uint64_t header_lines_ = 1;
  std::uint64_t last_step_ = std::numeric_limits<std::uint64_t>::max();
};

/// breaks.csv: one row per broken bond, appended as bonds break.
class BreakLog {
 public:
  BreakLog(const fs::path& file, const std::vector<FailureMode>& modes)
      : file_(file.string()), out_(file), modes_(modes) {
    out_.precision(12);
    out_ << "time_s,step,particle_a,particle_b,midpoint_x_m,midpoint_y_m,midpoint_z_m,modes";
    for (const FailureMode& m : modes_) out_ << ',' << m.name << '_' << m.unit;
    for (const FailureMode& m : modes_) out_ << ',' << m.name << "_limit_" << m.unit;
    out_ << ",released_energy_J\n";
  }
  void write_new(const Simulation& sim) {
    if (written_ == sim.breaks.size()) return;
    for (; written_ < sim.breaks.size(); ++written_) {
      const BreakRecord& r = sim.breaks[written_];
      const BreakEvent& e = r.event;
      const std::string modes = mode_names(modes_, e.modes);
      out_ << r.time << ',' << r.step << ',' << r.id_first << ',' << r.id_second << ','
           << r.midpoint.x() << ',' << r.midpoint.y() << ',' << r.midpoint.z() << ',' << modes;
      for (std::size_t m = 0; m < modes_.size(); ++m) out_ << ',' << e.measure[m];
      for (std::size_t m = 0; m < modes_.size(); ++m) out_ << ',' << e.limit[m];
      out_ << ',' << e.released_energy << '\n';
    }
    flush();
  }
  void flush() {
    out_.flush();
    if (!out_) throw IoError(file_);
  }

 private:
  std::string file_;
  std::ofstream out_;
  std::vector<FailureMode> modes_;
  std::size_t written_ = 0;
};

double solid_volume(const ParticleStore& p) {
  double v = 0.0;
  for (double r : p.radius) v += 4.0 / 3.0 * kPi * r * r * r;
  return v;
}

Json bond_summary(const Simulation& sim) {
  if (!sim.bond_model) return nullptr;
  const auto modes = sim.breaks_by_mode();
  Json by_mode = Json::object();
  for (std::size_t m = 0; m < modes.size(); ++m) by_mode[sim.failure_modes()[m].name] = modes[m];
  const double n = static_cast<double>(sim.particles.size());
  const double cn = sim.bonds_created() ? static_cast<double>(sim.bonds_initial()) / n : 0.0;
  return Json{
      {"model", sim.bond_info.name},
      {"created", sim.bonds_created()},
      {"contact_radius_multiplier", sim.bond_creation.contact_radius_multiplier},
      {"target_coordination_number", sim.bond_creation.target_coordination_number > 0.0
                                         ? Json(sim.bond_creation.target_coordination_number)
                                         : Json(nullptr)},
      {"contact_while_bonded", sim.bond_creation.contact_while_bonded},
      {"particles_without_bonds", sim.particles_without_bonds()},
      {"bonds_initial", sim.bonds_initial()},
      {"coordination_number", cn},
      {"coordination_number_z", 2.0 * cn},
      {"bonds_intact", sim.bonds_created() ? sim.bonds_intact() : 0},
      {"bonds_broken", sim.breaks.size()},
      {"bonds_removed_with_debris", sim.bonds_removed()},
      {"bonds_broken_by_mode", by_mode},
      {"bond_energy_J", sim.bond_energy()},
      {"dt_bond_limit_s", sim.dt_bond_limit()}};
}

Json make_summary(const Scenario& scenario, const Simulation& sim, double wall,
                  const RunOptions& options, RunStatus status, const std::string& stop_reason) {
  Json plugins = Json::array();
  const auto add_plugin = [&](const PluginInfo& i) {
    plugins.push_back({{"kind", to_string(i.kind)},
                       {"name", i.name},
                       {"version", i.version},
                       {"file", i.file.string()}});
  };
  add_plugin(sim.contact_info);
  if (sim.bond_model) add_plugin(sim.bond_info);
  Json geometry = Json::array();
  for (const auto& g : sim.geometry) {
    if (!g.plate) add_plugin(g.info);  // a kernel plate is not a plugin
    geometry.push_back({{"name", g.name},
                        {"model", g.info.name},
                        {"anchor_position_m", vec_json(g.anchor())},
                        {"reaction_force_N", vec_json(g.reaction_force)},
                        {"max_overlap_m", g.max_overlap},
                        {"contacts", g.contacts}});
  }
  const auto& ph = sim.phase_times();
  Json summary{
      {"scenario", scenario.name()},
      {"pelletdem_version", version()},
      {"pelletdem_commit", source_commit()},
      {"status", to_string(status)},
      {"stop_reason", stop_reason},
      {"particles", sim.particles.size()},
      {"particles_removed", sim.particles_removed()},
      {"solid_volume_m3", solid_volume(sim.particles)},
      {"total_mass_kg", std::accumulate(sim.particles.mass.begin(), sim.particles.mass.end(), 0.0)},
      {"contacts", sim.pair_contacts().size() + sim.wall_contacts().size()},
      {"particle_contacts", sim.pair_contacts().size()},
      {"geometry_contacts", sim.wall_contacts().size()},
      {"steps", sim.steps()},
      {"dt_s", sim.dt},
      {"dt_initial_s", sim.dt_initial()},
      {"dt_contact_limit_s", sim.dt_contact_limit()},
      {"dt_combined_limit_s", sim.dt_combined_limit()},
      {"dt_rayleigh_s", rayleigh_timestep(sim.particles, sim.materials)},
      {"simulated_time_s", sim.time()},
      {"wall_time_s", wall},
      {"steps_per_second", wall > 0 ? static_cast<double>(sim.steps()) / wall : 0.0},
      {"threads", options.threads},
      {"neighbor_rebuilds", sim.neighbors.rebuild_count()},
      {"phase_time_s",
       {{"neighbor", ph.neighbor},
        {"contacts", ph.contacts},
        {"bonds", ph.bonds},
        {"integration", ph.integration}}},
      {"kinetic_energy_J", sim.kinetic_energy()},
      {"linear_momentum_kg_m_per_s", vec_json(sim.linear_momentum())},
      {"plugins", plugins},
      {"geometry", geometry},
      {"seed", scenario.definition.seed},
      {"bonds", bond_summary(sim)}};
  if (sim.bond_model) {  // the bond KPIs also at the top level, as the compression study reads them
    for (const char* key :
         {"bonds_initial", "coordination_number", "bonds_broken", "bonds_broken_by_mode"}) {
      summary[key] = summary["bonds"][key];
    }
  }
  return summary;
}

/// scenario.json: the validated scenario with its defaults, its file paths made relative to the
/// output directory, so `pelletdem run DIR/scenario.json` repeats the run.
void write_resolved_scenario(const Scenario& scenario, OutputDirectory& out) {
  Json doc = scenario.document;
  const fs::path here = fs::absolute(out.path());
  const auto relocate = [&](Json& path_value) {
    const fs::path target = fs::absolute(scenario.base_dir / path_value.get<std::string>());
    path_value = target.lexically_normal().lexically_relative(here.lexically_normal()).string();
  };
  if (doc["particles"].contains("file")) relocate(doc["particles"]["file"]["path"]);
  if (doc.contains("plugins")) {
    for (auto& p : doc["plugins"]) relocate(p);
  }
  std::ofstream file(out.file("scenario.json"));
  file << doc.dump(2) << '\n';
  if (!file) throw IoError((out.path() / "scenario.json").string());
}

}  // namespace

double planned_run_steps(const Scenario& scenario, const Run& run) {
  const Simulation& sim = *run.simulation;
  const StopDefinition& stop = scenario.definition.stop;
  double planned = std::min(stop.max_steps, std::ceil(stop.end_time / sim.dt));
  if (run.protocol->planned_steps(sim) > 0.0)
    planned = std::min(planned, run.protocol->planned_steps(sim));
  if (!std::isfinite(planned))
    throw InputError("/stop", "needs end_time or max_steps (or a compression protocol)");
  return planned;
}

bool run_ends_on_protocol(const Scenario& scenario, const Run& run) {
  const double protocol_steps = run.protocol->planned_steps(*run.simulation);
  return protocol_steps > 0.0 && protocol_steps <= planned_run_steps(scenario, run) * (1.0 + 1e-12);
}

RunPlan check_run_plan(const Scenario& scenario, const Run& run) {
  const Simulation& sim = *run.simulation;
  const LimitsDefinition& limits = scenario.definition.limits;
  const OutputDefinition& output = scenario.definition.output;
  RunPlan plan;
  plan.steps = planned_run_steps(scenario, run);
  const auto n = static_cast<double>(sim.particles.size());
  const auto bonds = static_cast<double>(sim.bonds.size());
  // Per-item sizes measured on the stores: about 0.4 kB per particle (state, loads, neighbour
  // slots), 0.5 kB per bond (12x12 state, loads, limits) and 6 contacts of 0.2 kB per particle.
  plan.memory_bytes = n * (400.0 + 6.0 * 200.0) + bonds * 500.0;
  plan.vtk_frames = std::min<std::uint64_t>(output.vtk_frames,
                                            static_cast<std::uint64_t>(std::min(plan.steps, 1e18)));
  // A thinning cadence (a run that ends before its bound) keeps up to twice the count at once.
  const double kept = run_ends_on_protocol(scenario, run) ? 2.0 : 1.0;
  const auto frames = kept * static_cast<double>(plan.vtk_frames);
  const auto rows = kept * std::min(plan.steps, static_cast<double>(output.force_samples));
  // ASCII VTK: about 0.25 kB per particle and 0.1 kB per bond in each frame; 0.2 kB per force
  // row and geometry; 0.15 kB per break record (every bond at most once).
  plan.output_bytes =
      frames * (n * 250.0 + bonds * 100.0) +
      rows * 200.0 * static_cast<double>(std::max<std::size_t>(1, sim.geometry.size())) +
      bonds * 150.0;
  // "the run plans <value> <what>, more than the limit <limit> (…)"
  const auto refuse = [](const char* key, const std::string& what, double value, double limit) {
    throw InputError(std::string("/limits/") + key, "the run plans " + format_number(value) + " " +
                                                        what + ", more than the limit " +
                                                        format_number(limit) + " (raise /limits/" +
                                                        key + " if this is intended)");
  };
  // 2^63 keeps every step counter and output spacing exact in an unsigned 64-bit integer.
  const double step_limit = std::min(limits.max_steps, 9.2e18);
  if (plan.steps > step_limit) {
    refuse(
        "max_steps",
        "time steps (dt " + format_number(sim.dt) + " s; from /stop or the protocol's max_strain)",
        plan.steps, step_limit);
  }
  if (n > limits.max_particles) refuse("max_particles", "particles", n, limits.max_particles);
  if (plan.memory_bytes > limits.max_memory)
    refuse("max_memory", "bytes of memory (estimate)", plan.memory_bytes, limits.max_memory);
  if (plan.output_bytes > limits.max_output)
    refuse("max_output", "bytes of output (estimate, from /output)", plan.output_bytes,
           limits.max_output);
  return plan;
}

void write_json_atomically(const fs::path& file, const Json& value) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << value.dump(2) << '\n';
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp);
      throw IoError(file.string());
    }
  }
  fs::rename(tmp, file);
}

namespace {

/// What the run driver carries between steps beyond the kernel and the protocol: the output
/// cadence fixed at the start, the position in forces.csv, the VTK frames, the wall time.
struct DriverState {
  double planned_steps = 0.0;
  ThinningCadence vtk, forces;         ///< when frames and force rows are due
  std::uint64_t forces_bytes = 0;      ///< length of forces.csv at the checkpoint
  std::uint64_t forces_last_step = 0;  ///< the step of its last row then
  double wall_before = 0.0;            ///< s spent by earlier segments of a resumed run
  double logged_dt = 0.0;
  std::uint64_t resumed_from = 0;  ///< step of the checkpoint this segment started from (0: none)
};

// The driver's part of a checkpoint: one field list for both directions (its order is the format).
template <class Archive, class State>  // State: DriverState, const when writing
void driver_fields(Archive& a, State& d) {
  a.io(d.planned_steps);
  ThinningCadence::fields(a, d.vtk);
  ThinningCadence::fields(a, d.forces);
  a.io(d.forces_bytes);
  a.io(d.forces_last_step);
  a.io(d.wall_before);
  a.io(d.logged_dt);
}

std::vector<char> checkpoint_payload(const Simulation& sim, const Protocol& protocol, DriverState d,
                                     const VtkSeries& vtk) {
  StateWriter out;
  sim.save_state(out);
  protocol.save_state(out);
  driver_fields(out, std::as_const(d));
  vtk.save_state(out);
  return out.bytes();
}

/// FNV-1a of the kernel state: equal for two runs exactly when their states are bit-identical.
std::string state_hash(const Simulation& sim) {
  StateWriter out;
  sim.save_state(out);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx",
                static_cast<unsigned long long>(fnv1a(out.bytes().data(), out.bytes().size())));
  return text;
}

/// A directory whose run ended on its own (failure, no failure, completed) has nothing to resume.
void require_resumable(const fs::path& dir) {
  const fs::path summary = dir / "summary.json";
  std::error_code ec;
  if (!fs::exists(summary, ec)) return;  // killed outright: the checkpoint is all there is
  std::ifstream in(summary);
  const Json s = Json::parse(in, nullptr, false);
  const std::string status = s.is_object() && s.contains("status") && s["status"].is_string()
                                 ? s["status"].get<std::string>()
                                 : "";
  if (status != "interrupted" && status != "io_error")
    throw InputError("--resume", "the run in '" + dir.string() + "' ended with status '" + status +
                                     "'; only an interrupted run can be resumed");
}

}  // namespace

Json run_simulation(const Scenario& scenario, Run& run, const RunOptions& options) {
  Simulation& sim = *run.simulation;
  Protocol& protocol = *run.protocol;
  const StopDefinition& stop = scenario.definition.stop;
  DriverState d;
  d.planned_steps = check_run_plan(scenario, run).steps;
  // Results do not depend on the thread count (no floating-point reductions), so it may change.
  ThreadGovernor governor(options.threads, options.adaptive_threads);
  if (governor.max_threads() < options.threads && !options.quiet)
    spdlog::warn("--threads {}: this process may run on {} cores; using at most {} threads",
                 options.threads, omp_get_num_procs(), governor.max_threads());
  // The VTK frames carry each sphere's orientation (from the start of the run); nothing else
  // needs it, so it is integrated only then. (They also need the bonds' loads, which the build
  // keeps for them.)
  if (scenario.definition.output.vtk_frames > 0) sim.particles.track_orientation();

  if (options.resume) require_resumable(options.out_dir);
  OutputDirectory out(options.out_dir, options.overwrite, options.resume);
  if (!options.resume) write_resolved_scenario(scenario, out);
  const std::uint64_t fingerprint = fingerprint_of_file(out.file("scenario.json"));
  const fs::path summary_file = out.file("summary.json");
  const fs::path progress_file = out.file("progress.json");
  out.file("progress.json.tmp");
  out.file("summary.json.tmp");
  const fs::path checkpoint_file = out.file(kCheckpointName);
  out.file(std::string(kCheckpointName) + ".tmp");
  VtkSeries vtk(out, sim.failure_modes(), scenario.definition.analysis.fines_sieve,
                vtk_encoding_from_name(scenario.definition.output.vtk_format));
  std::optional<ForceSeries> forces;
  if (options.resume) {
    const std::vector<char> payload = read_checkpoint_file(checkpoint_file, fingerprint);
    StateReader in(payload.data(), payload.size());
    try {
      sim.restore_state(in);
      protocol.restore_state(in);
      driver_fields(in, d);
      vtk.restore_state(in);
      if (!in.at_end()) throw StateFormatError("it has bytes after the run driver's state");
    } catch (const StateFormatError& e) {
      throw InputError("--resume", "checkpoint '" + checkpoint_file.string() +
                                       "' does not match this scenario: " + e.what());
    }
    d.resumed_from = sim.steps();
    forces.emplace(out.file("forces.csv"), sim, d.forces_bytes, d.forces.items(),
                   d.forces_last_step);
  } else {
    forces.emplace(out.file("forces.csv"), sim);
    // A protocol that stops on its own (force drop, rebound) ends before its bound: thinning.
    const bool exact = !run_ends_on_protocol(scenario, run);
    d.vtk = ThinningCadence(scenario.definition.output.vtk_frames, d.planned_steps, exact);
    d.forces = ThinningCadence(scenario.definition.output.force_samples, d.planned_steps, exact);
    d.logged_dt = sim.dt;
  }
  out.file("forces.csv.tmp");
  std::optional<BreakLog> break_log;  // rewritten whole from the breaks so far on a resume
  if (sim.bond_model) break_log.emplace(out.file("breaks.csv"), sim.failure_modes());
  protocol.open_outputs(out, sim);
  const bool vtk_on = scenario.definition.output.vtk_frames > 0;

  if (!options.quiet) {
    spdlog::info(
        "{}: {} particles, {} geometries, dt = {:.4g} s (Rayleigh {:.4g} s), about {:.0f} steps{}",
        scenario.name(), sim.particles.size(), sim.geometry.size(), sim.dt,
        rayleigh_timestep(sim.particles, sim.materials), d.planned_steps,
        options.resume ? fmt::format(", resumed at step {}", sim.steps()) : std::string());
  }
  const bool ends_on_protocol = run_ends_on_protocol(scenario, run);
  ProgressDisplay display(options.progress_bar && !options.quiet);
  const double first_fraction =
      std::min(1.0, std::max(stop_fraction(stop, sim), protocol.progress(sim)));
  const auto t0 = Clock::now();
  auto last_report = t0, last_checkpoint = t0;
  std::uint64_t last_steps = sim.steps();
  RunStatus status = RunStatus::completed;
  std::string stop_reason;
  const auto elapsed = [&] {
    return d.wall_before + std::chrono::duration<double>(Clock::now() - t0).count();
  };
  const auto write_checkpoint = [&] {
    DriverState now = d;  // as a resumed segment will start: at this length and wall time
    now.forces_bytes = forces->size();
    now.forces_last_step = forces->last_step();
    now.wall_before = elapsed();
    write_checkpoint_file(checkpoint_file, fingerprint,
                          checkpoint_payload(sim, protocol, now, vtk));
    last_checkpoint = Clock::now();
  };
  const bool checkpointing =
      options.checkpoint_every_steps > 0 || options.checkpoint_every_seconds > 0.0;
  if (!options.resume) {
    if (vtk_on) {
      vtk.write_frame(sim);
      d.vtk.kept();
    }
    forces->write(sim);
    d.forces.kept();
  }
  if (break_log) break_log->write_new(sim);
  const auto make = [&](RunStatus st, const std::string& reason) {
    Json summary = make_summary(scenario, sim, elapsed(), options, st, reason);
    summary["state_hash"] = state_hash(sim);
    summary["resumed_from_step"] = d.resumed_from > 0 ? Json(d.resumed_from) : Json(nullptr);
    summary["thread_use"] = governor.report();
    return summary;
  };
  try {
    for (;;) {
      if (sim.time() >= stop.end_time * (1.0 - 1e-12)) {
        stop_reason = "end_time";
        break;
      }
      if (static_cast<double>(sim.steps()) >= stop.max_steps) {
        stop_reason = "max_steps";
        break;
      }
      protocol.before_step(sim);
      // The governor compares thread counts by the step's own time: not the protocol's samples
      // (a CSV row, energy sums) nor the outputs below, which run on one thread either way.
      const auto step_start = governor.adaptive() ? Clock::now() : Clock::time_point{};
      sim.step();
      const double step_seconds =
          governor.adaptive() ? std::chrono::duration<double>(Clock::now() - step_start).count()
                              : 0.0;
      protocol.after_step(sim);
      const std::uint64_t n = sim.steps();
      governor.after_step(n, step_seconds);
      if (protocol.finished()) {
        status = protocol.status();
        stop_reason = protocol.stop_reason();
        break;
      }
      bool thinned = false;
      if (d.forces.due(n)) {
        forces->write(sim);
        if (d.forces.kept()) {
          forces->drop_odd_rows();
          thinned = true;
        }
      }
      if (break_log) break_log->write_new(sim);
      if (d.vtk.due(n)) {
        vtk.write_frame(sim);
        if (d.vtk.kept()) {
          vtk.drop_odd_frames();
          thinned = true;
        }
      }
      // A checkpoint always matches the thinned files (a resume checks forces.csv's rows).
      if (thinned && checkpointing) write_checkpoint();
      int signal = interrupt_signal();
      if (signal == 0 && options.interrupt_at_step > 0 && n == options.interrupt_at_step)
        signal = SIGTERM;  // a test's stand-in for a signal after this step
      if (signal != 0) {
        // The step's outputs are written: the checkpoint continues exactly after them.
        write_checkpoint();
        status = RunStatus::interrupted;
        stop_reason = signal_name(signal);
        break;
      }
      if (options.checkpoint_every_steps > 0 && n % options.checkpoint_every_steps == 0)
        write_checkpoint();
      if (n % 256 == 0) {
        if (sim.dt < 0.9 * d.logged_dt) {
          display.clear();
          if (!options.quiet)
            spdlog::info(
                "step {}: dt reduced to {:.4g} s (contacts stiffen under load; stability "
                "bound {:.4g} s)",
                n, sim.dt, sim.dt_contact_limit());
          d.logged_dt = sim.dt;
        }
        const auto now = Clock::now();
        const double since = std::chrono::duration<double>(now - last_report).count();
        if (options.checkpoint_every_seconds > 0.0 &&
            std::chrono::duration<double>(now - last_checkpoint).count() >=
                options.checkpoint_every_seconds)
          write_checkpoint();
        if (elapsed() > stop.max_wall_time) {
          // A free run hit its wall-time limit; a compression or an impact reports what it
          // reached (a compression not yet failed: no_failure; an impact: broken or not).
          status = protocol.status() == RunStatus::completed ? RunStatus::wall_time_limit
                                                             : protocol.status();
          stop_reason = "max_wall_time";
          break;
        }
        if (since >= options.progress_interval_s) {
          const double rate = static_cast<double>(n - last_steps) / since;
          const double frac =
              std::min(1.0, std::max(stop_fraction(stop, sim), protocol.progress(sim)));
          // The time left at this segment's mean pace through the fraction (the step count
          // changes with dt, the fraction does not).
          const double segment = std::chrono::duration<double>(now - t0).count();
          const double eta = frac > first_fraction
                                 ? (1.0 - frac) * segment / (frac - first_fraction)
                                 : std::numeric_limits<double>::infinity();
          const std::string note = protocol.progress_note(sim);
          const std::string eta_text =
              std::isfinite(eta) ? format_number(std::round(eta)) + " s" : std::string("?");
          // The fraction and ETA first: a terminal line cut to its width keeps them.
          std::string text = ends_on_protocol
                                 ? fmt::format("{:.1f} % | ETA at most {} (to {})", 100.0 * frac,
                                               eta_text, protocol.progress_bound())
                                 : fmt::format("{:.1f} % | ETA {}", 100.0 * frac, eta_text);
          text += fmt::format(" | step {} | t = {:.4g} s | {:.0f} steps/s{}", n, sim.time(), rate,
                              note.empty() ? "" : " | " + note);
          if (!options.quiet) display.update(frac, text);
          // The run so far, for a user plotting a live run (written even with --quiet).
          const Json progress{
              {"step", n},
              {"time_s", sim.time()},
              {"dt_s", sim.dt},
              {"fraction", frac},
              {"fraction_of", ends_on_protocol ? protocol.progress_bound() : "stop criteria"},
              {"eta_s", std::isfinite(eta) ? Json(eta) : Json(nullptr)},
              {"eta_is_upper_bound", ends_on_protocol},
              {"steps_per_s", rate},
              {"wall_time_s", elapsed()},
              {"bonds_broken", sim.breaks.size()},
              {"protocol", protocol.progress_json(sim)}};
          write_json_atomically(progress_file, progress);
          if (options.on_progress) options.on_progress(progress);
          last_report = now;
          last_steps = n;
        }
      }
    }
    display.finish();
    sim.remove_escaped_particles();
    sim.check_health();
    // A compression run that ended on a stop criterion before failing did not fail.
    if (status == RunStatus::completed && protocol.status() != RunStatus::completed)
      status = protocol.status();
    // The last state (after an interruption: after the checkpoint, which a resume cuts back to).
    if (forces->last_step() != sim.steps()) forces->write(sim);
    if (break_log) break_log->write_new(sim);
    if (vtk_on && !(vtk.frames() > 0 && vtk.last_time() == sim.time())) vtk.write_frame(sim);
    Json summary = make(status, stop_reason);
    summary["vtk_frames"] = vtk.frames();
    if (status == RunStatus::interrupted) {
      summary["interrupted"] = {{"signal", stop_reason},
                                {"step", sim.steps()},
                                {"time_s", sim.time()},
                                {"checkpoint", kCheckpointName}};
    }
    const Json protocol_results = protocol.finish(out, sim);
    summary.update(protocol_results);
    const FragmentAnalysis fragments =
        analyze_fragments(fragment_input(sim), scenario.definition.analysis.fines_sieve);
    write_fragments_csv(out.file("fragments.csv"), fragments);
    summary["fragments"] = fragment_summary(fragments);
    summary["fragments"]["plot"] =
        plot_fragment_distribution(out.file("fragments.csv"), out.file("fragments.png"),
                                   fragments.sieve,
                                   "fragments at t = " + format_number(sim.time()) + " s, " +
                                       std::to_string(fragments.fragments.size()) + " pieces",
                                   out.file("fragments.svg"))
            ? nlohmann::json("fragments.png")
            : nlohmann::json(nullptr);
    // A KPI that is not a finite number is an error, never a null in a summary that looks done.
    for (const auto& [key, value] : protocol_results.items()) {
      if (value.is_number_float() && !std::isfinite(value.get<double>()))
        throw RunError(
            sim.steps(),
            "the result " + key + " is not a finite number; check the specimen size and loads");
    }
    write_json_atomically(summary_file, summary);
    out.finalize();
    return summary;
  } catch (const IoError& e) {
    // The summary says why the run stopped, if it can still be written.
    try {
      Json summary = make(RunStatus::io_error, "io_error");
      summary["error"] = {{"step", sim.steps()}, {"cause", e.what()}};
      write_json_atomically(summary_file, summary);
      out.finalize();
    } catch (const IoError&) {
    }
    throw;
  } catch (const RunError& e) {
    forces->flush();
    if (break_log) break_log->write_new(sim);
    Json summary = make(RunStatus::unstable, "error");
    summary["error"] = {{"step", e.step()}, {"cause", e.cause()}};
    write_json_atomically(summary_file, summary);
    out.finalize();
    throw;
  }
}

}  // namespace pelletdem
