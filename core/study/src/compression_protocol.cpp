// SPDX-License-Identifier: MIT
#include "pelletdem/compression_protocol.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"
#include "pelletdem/gnuplot_plot.hpp"
#include "pelletdem/simulation.hpp"
#include "pelletdem/stress_strain_plot.hpp"

namespace pelletdem {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

}  // namespace

CompressionProtocol::CompressionProtocol(CompressionSettings settings, Simulation& sim)
    : s_(std::move(settings)) {
  axis_ = s_.diametrical ? Vec3::UnitX() : Vec3::UnitZ();
  const auto& p = sim.particles;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double c = p.position[i].dot(axis_);
    lo = std::min(lo, c - p.radius[i]);
    hi = std::max(hi, c + p.radius[i]);
  }
  l0_ = hi - lo;
  const double plate_speed = s_.each_plate ? s_.closing_speed : 0.5 * s_.closing_speed;
  closing_rate_ = 2.0 * plate_speed;
  const Index material = *sim.materials.find(s_.plate_material);
  const std::string low_name = s_.diametrical ? "left" : "bottom";
  const std::string high_name = s_.diametrical ? "right" : "top";
  bottom_ = sim.add_plate(low_name, material, Plane{lo * axis_, axis_, plate_speed * axis_});
  top_ = sim.add_plate(high_name, material, Plane{hi * axis_, -axis_, -plate_speed * axis_});
  next_sample_ = s_.sample_every_closing;
}

double CompressionProtocol::stress_of(double force) const {
  const double r = 0.5 * s_.pellet_diameter;
  return s_.diametrical ? force / (r * s_.pellet_length) : force / (kPi * r * r);
}

void CompressionProtocol::after_step(const Simulation& sim) {
  const GeometryEntry& bottom = sim.geometry[bottom_];
  const GeometryEntry& top = sim.geometry[top_];
  // Compression-positive loading-axis force the particles exert on each plate.
  sum_bottom_ += -bottom.reaction_force.dot(bottom.plate->normal);
  sum_top_ += -top.reaction_force.dot(top.plate->normal);
  ++accumulated_;
  const double gap = (top.plate->point - bottom.plate->point).dot(axis_);
  if (l0_ - gap >= next_sample_) {
    take_sample(sim);
    next_sample_ += s_.sample_every_closing;
  }
}

namespace {

/// curve.csv header: one broken_<mode> column per declared failure mode.
void write_curve_header(std::ostream& out, const std::vector<std::string>& modes) {
  out << "time_s,plate_gap_m,force_top_N,force_bottom_N,force_N,length_m,strain,stress_Pa,"
         "brazilian_stress_Pa,bonds_broken";
  for (const std::string& m : modes) out << ",broken_" << m;
  out << ",kinetic_energy_J,bond_energy_J\n";
}

void write_curve_row(std::ostream& out, const CompressionSample& c) {
  out << c.time << ',' << c.gap << ',' << c.force_top << ',' << c.force_bottom << ',' << c.force
      << ',' << c.length << ',' << c.strain << ',' << c.stress << ',' << c.brazilian_stress << ','
      << c.broken;
  for (std::size_t n : c.broken_by_mode) out << ',' << n;
  out << ',' << c.kinetic_energy << ',' << c.bond_energy << '\n';
}

}  // namespace

void CompressionProtocol::take_sample(const Simulation& sim) {
  const GeometryEntry& bottom = sim.geometry[bottom_];
  const GeometryEntry& top = sim.geometry[top_];
  CompressionSample c{};
  c.time = sim.time();
  c.gap = (top.plate->point - bottom.plate->point).dot(axis_);
  c.force_top = sum_top_ / static_cast<double>(accumulated_);
  c.force_bottom = sum_bottom_ / static_cast<double>(accumulated_);
  c.force = 0.5 * (c.force_top + c.force_bottom);
  c.length = c.gap + top.max_overlap + bottom.max_overlap;
  c.strain = (l0_ - c.length) / l0_;
  c.stress = stress_of(c.force);
  const double r = 0.5 * s_.pellet_diameter;
  c.brazilian_stress = c.force / (kPi * r * s_.pellet_length);
  c.broken = sim.breaks.size();
  c.broken_by_mode = sim.breaks_by_mode();
  c.kinetic_energy = sim.kinetic_energy();
  c.bond_energy = sim.bond_energy();
  samples_.push_back(c);
  if (curve_) {
    write_curve_row(*curve_, c);
    curve_->flush();
    if (!*curve_) throw IoError(curve_file_);
  }
  sum_top_ = sum_bottom_ = 0.0;
  accumulated_ = 0;

  peak_force_ = std::max(peak_force_, c.force);
  if (c.strain > s_.min_failure_strain && c.force <= (1.0 - s_.drop_fraction) * peak_force_) {
    if (++below_ >= s_.drop_samples) {
      finished_ = true;
      status_ = RunStatus::failure;
      stop_reason_ = "force drop";
    }
  } else {
    below_ = 0;
  }
  if (!finished_ && c.strain >= s_.max_strain) {
    finished_ = true;
    status_ = RunStatus::no_failure;
    stop_reason_ = "max_strain";
  }
}

double CompressionProtocol::planned_steps(const Simulation& sim) const {
  return s_.max_strain * l0_ / (closing_rate_ * sim.dt);
}

double CompressionProtocol::progress(const Simulation&) const {
  return samples_.empty() ? 0.0 : samples_.back().strain / s_.max_strain;
}

std::size_t CompressionProtocol::peak_sample() const {
  std::size_t peak = 0;
  for (std::size_t k = 1; k < samples_.size(); ++k)
    if (samples_[k].force > samples_[peak].force) peak = k;
  return peak;
}

std::string CompressionProtocol::progress_note(const Simulation&) const {
  if (samples_.empty()) return "strain 0";
  const CompressionSample& now = samples_.back();
  const std::size_t peak = peak_sample();
  const double of_peak = peak_force_ > 0.0 ? now.force / peak_force_ : 0.0;
  char text[200];
  std::snprintf(text, sizeof text,
                "strain %.4f | peak so far %.4g MPa at strain %.4f, force now %.0f %% of it "
                "(stops below %.0f %%)",
                now.strain, 1e-6 * samples_[peak].stress, samples_[peak].strain, 100.0 * of_peak,
                100.0 * (1.0 - s_.drop_fraction));
  return text;
}

void CompressionProtocol::set_experiment(const fs::path& file, const std::string& pellet) {
  const SpecimenGeometry g{s_.diametrical, s_.pellet_diameter, s_.pellet_length};
  experiment_ = read_experiment(file, pellet, s_.diametrical ? "diametrical" : "uniaxial", g);
  experiment_file_ = file;
}

Json CompressionProtocol::progress_json(const Simulation&) const {
  if (samples_.empty()) return Json::object();
  const std::size_t peak = peak_sample();
  const CompressionSample& now = samples_.back();
  return {{"samples", samples_.size()},
          {"strain", now.strain},
          {"stress_Pa", now.stress},
          {"force_N", now.force},
          {"peak_stress_so_far_Pa", samples_[peak].stress},
          {"strain_at_peak_so_far", samples_[peak].strain},
          {"bonds_broken", now.broken}};
}

std::string CompressionProtocol::progress_bound() const {
  return "max_strain " + format_number(s_.max_strain) + "; a failure stops it earlier";
}

void CompressionProtocol::open_outputs(OutputDirectory& out, const Simulation& sim) {
  mode_names_.clear();
  for (const FailureMode& m : sim.failure_modes()) mode_names_.push_back(m.name);
  curve_file_ = out.file("curve.csv").string();
  curve_ = std::make_unique<std::ofstream>(curve_file_);
  curve_->precision(12);
  write_curve_header(*curve_, mode_names_);
  for (const auto& c : samples_) write_curve_row(*curve_, c);
  curve_->flush();
  if (!*curve_) throw IoError(curve_file_);
}

void CompressionProtocol::save_state(StateWriter& out) const {
  out.put(l0_);
  out.put(closing_rate_);
  out.put(next_sample_);
  out.put(sum_top_);
  out.put(sum_bottom_);
  out.put<std::uint64_t>(accumulated_);
  out.put(peak_force_);
  out.put(below_);
  out.put<std::uint8_t>(finished_ ? 1 : 0);
  out.put(status_);
  out.put(stop_reason_);
  out.put<std::uint64_t>(samples_.size());
  for (const CompressionSample& c : samples_) {
    for (double v : {c.time, c.gap, c.force_top, c.force_bottom, c.force, c.length, c.strain,
                     c.stress, c.brazilian_stress, c.kinetic_energy, c.bond_energy})
      out.put(v);
    out.put<std::uint64_t>(c.broken);
    std::vector<std::uint64_t> by_mode(c.broken_by_mode.begin(), c.broken_by_mode.end());
    out.put(by_mode);
  }
}

void CompressionProtocol::restore_state(StateReader& in) {
  in.get(l0_);
  in.get(closing_rate_);
  in.get(next_sample_);
  in.get(sum_top_);
  in.get(sum_bottom_);
  accumulated_ = in.get<std::uint64_t>();
  in.get(peak_force_);
  in.get(below_);
  finished_ = in.get<std::uint8_t>() != 0;
  in.get(status_);
  in.get(stop_reason_);
  const auto n = in.get<std::uint64_t>();
  samples_.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    CompressionSample c{};
    for (double* v : {&c.time, &c.gap, &c.force_top, &c.force_bottom, &c.force, &c.length,
                      &c.strain, &c.stress, &c.brazilian_stress, &c.kinetic_energy, &c.bond_energy})
      in.get(*v);
    c.broken = in.get<std::uint64_t>();
    std::vector<std::uint64_t> by_mode;
    in.get(by_mode);
    c.broken_by_mode.assign(by_mode.begin(), by_mode.end());
    samples_.push_back(std::move(c));
  }
}

Json CompressionProtocol::finish(OutputDirectory& out_dir, const Simulation& sim) {
  if (!curve_) open_outputs(out_dir, sim);  // a caller that did not stream gets the whole curve now
  curve_->close();
  const fs::path curve = curve_file_;
  std::vector<CurvePoint> points;
  for (const auto& c : samples_) points.push_back({c.strain, c.stress});
  const CurveAnalysis analysis = analyze_curve(points);
  Json kpis = analysis.to_json();
  // Quasi-static check: kinetic over stored bond energy on the loading branch, from the first
  // sample at 10 % of the peak force (before it both energies are near zero) to the peak.
  double ke_ratio = 0.0;
  const double from_force = samples_.empty() ? 0.0 : 0.1 * samples_[analysis.peak_index].force;
  bool loading = false;
  for (std::size_t k = 0; k < samples_.size() && k <= analysis.peak_index; ++k) {
    loading = loading || samples_[k].force >= from_force;
    if (loading && samples_[k].bond_energy > 0.0)
      ke_ratio = std::max(ke_ratio, samples_[k].kinetic_energy / samples_[k].bond_energy);
  }
  const auto broken_json = [this](const CompressionSample& c) {
    Json j{{"total", c.broken}};
    for (std::size_t m = 0; m < mode_names_.size() && m < c.broken_by_mode.size(); ++m)
      j[mode_names_[m]] = c.broken_by_mode[m];
    return j;
  };
  Json out = {{"protocol", s_.diametrical ? "diametrical" : "uniaxial"},
              {"closing_speed_m_per_s", closing_rate_},
              {"initial_length_m", l0_},
              {"samples", samples_.size()},
              {"peak_force_N", samples_.empty() ? 0.0 : samples_[analysis.peak_index].force},
              {"max_kinetic_to_bond_energy_10pct_to_peak", ke_ratio}};
  out.update(kpis);
  if (s_.diametrical && !samples_.empty())
    out["peak_brazilian_stress_Pa"] = samples_[analysis.peak_index].brazilian_stress;
  if (!samples_.empty()) {
    out["bonds_broken_at_peak"] = broken_json(samples_[analysis.peak_index]);
    out["bonds_broken_at_end"] = broken_json(samples_.back());
  }
  StressStrainFigure figure;
  figure.curve_csv = curve;
  figure.png = out_dir.file("stress_strain.png");
  figure.svg = out_dir.file("stress_strain.svg");
  figure.script = out_dir.file("stress_strain.gp");
  figure.title = std::string(s_.diametrical ? "diametrical" : "uniaxial") + " compression, " +
                 std::to_string(sim.particles.size()) + " spheres";
  for (std::size_t k = 0; k < samples_.size() && k <= analysis.peak_index; ++k)
    figure.peak_plot_strain = std::max(figure.peak_plot_strain, samples_[k].strain);
  figure.experiment = experiment_ ? &*experiment_ : nullptr;
  if (experiment_) out["experiment"] = experiment_summary(*experiment_, experiment_file_, analysis);
  const bool plotted = !samples_.empty() && plot_stress_strain(figure, analysis);
  out["plot"] = plotted ? Json("stress_strain.png") : Json(nullptr);
  out["plot_svg"] = plotted ? Json("stress_strain.svg") : Json(nullptr);
  return out;
}

}  // namespace pelletdem
