// SPDX-License-Identifier: MIT
#include "pelletdem/impact_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"
#include "pelletdem/gnuplot_plot.hpp"
#include "pelletdem/random.hpp"
#include "pelletdem/simulation.hpp"

namespace pelletdem {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

constexpr std::uint64_t kOrientationStream = 0x6f7269656e74ULL;  // "orient"

const char* orientation_name(ImpactOrientation o) {
  switch (o) {
    case ImpactOrientation::axial:
      return "axial";
    case ImpactOrientation::lateral:
      return "lateral";
    case ImpactOrientation::random:
      return "random";
  }
  return "axial";
}

/// The rotation that turns the pellet's axis (z) to its orientation against direction d.
Eigen::Quaterniond orientation_rotation(const ImpactSettings& s, const Vec3& d) {
  const Vec3 axis = Vec3::UnitZ();
  switch (s.orientation) {
    case ImpactOrientation::axial:
      return Eigen::Quaterniond::FromTwoVectors(axis, d);
    case ImpactOrientation::lateral: {
      Vec3 across = d.cross(Vec3::UnitX());
      if (across.norm() < 0.1) across = d.cross(Vec3::UnitY());
      return Eigen::Quaterniond::FromTwoVectors(axis, across.normalized());
    }
    case ImpactOrientation::random: {
      KeyedRng rng(hash_combine(s.orientation_seed, kOrientationStream));
      const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
      return uniform_rotation(u1, u2, u3);
    }
  }
  return Eigen::Quaterniond::Identity();
}

}  // namespace

Eigen::Quaterniond uniform_rotation(double u1, double u2, double u3) {
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double t2 = 2.0 * kPi * u2, t3 = 2.0 * kPi * u3;
  return Eigen::Quaterniond(b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3))
      .normalized();
}

ImpactProtocol::ImpactProtocol(ImpactSettings settings, double fines_sieve, Simulation& sim)
    : s_(std::move(settings)), fines_sieve_(fines_sieve) {
  const double g = sim.gravity.norm();
  direction_ = g > 0.0 ? Vec3(sim.gravity / g) : Vec3(-Vec3::UnitZ());
  auto& p = sim.particles;
  Vec3 centre = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    centre += p.mass[i] * p.position[i];
    total_mass_ += p.mass[i];
  }
  centre /= total_mass_;
  const Eigen::Matrix3d turn = orientation_rotation(s_, direction_).toRotationMatrix();
  for (std::size_t i = 0; i < p.size(); ++i)
    p.position[i] = centre + turn * (p.position[i] - centre);
  // The plate: normal −d, `gap` beyond the sphere reaching furthest along d.
  double front = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    front = std::max(front, p.position[i].dot(direction_) + p.radius[i]);
  plate_offset_ = front + s_.gap;
  const Index material = *sim.materials.find(s_.plate_material);
  plate_ = sim.add_plate("target", material,
                         Plane{plate_offset_ * direction_, -direction_, Vec3::Zero()});
  if (s_.impact_speed * s_.impact_speed - 2.0 * sim.gravity.dot(direction_) * s_.gap < 0.0)
    throw InputError("/protocol/gap", "the pellet cannot reach the impact speed over this gap");
  launch(sim, std::vector<std::uint8_t>(p.size(), 1));
}

void ImpactProtocol::launch(Simulation& sim, const std::vector<std::uint8_t>& keep) {
  auto& p = sim.particles;
  std::vector<Index> debris;
  double front = -std::numeric_limits<double>::infinity();
  launched_mass_ = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!keep[i]) {
      debris.push_back(static_cast<Index>(i));
      continue;
    }
    front = std::max(front, p.position[i].dot(direction_) + p.radius[i]);
    launched_mass_ += p.mass[i];
  }
  if (!debris.empty()) sim.remove_particles(debris);
  // Back to `gap` from the plate, at the speed that makes the touch the impact speed.
  const Vec3 shift = (plate_offset_ - s_.gap - front) * direction_;
  const double v2 = s_.impact_speed * s_.impact_speed - 2.0 * sim.gravity.dot(direction_) * s_.gap;
  const Vec3 v0 = std::sqrt(std::max(v2, 0.0)) * direction_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!keep[i] || p.kinematic[i]) continue;
    p.position[i] += shift;
    p.velocity[i] = v0;
    p.angular_velocity[i] = Vec3::Zero();
  }
  breaks_at_launch_ = sim.breaks.size();
  max_force_ = time_of_max_force_ = 0.0;
  first_contact_ = last_contact_ = resting_since_ = -1.0;
}

void ImpactProtocol::before_step(Simulation& sim) {
  if (!relaunch_) return;
  relaunch_ = false;
  const FragmentAnalysis a = fragments(sim);
  const std::size_t largest = largest_live_fragment(a, sim).first;
  std::vector<std::uint8_t> keep(sim.particles.size(), 0);
  bool any = false;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    const std::size_t f = a.fragment_of[i];
    keep[i] =
        !sim.particles.kinematic[i] &&
        (s_.relaunch_all_above_sieve ? a.fragments[f].sieve_size >= fines_sieve_ : f == largest);
    any = any || keep[i];
  }
  if (!any) {  // all fines: nothing goes again, and the chain ends here
    finished_ = true;
    stop_reason_ = "nothing_to_relaunch";
    status_ = breakage_status(a);
    return;
  }
  launch(sim, keep);
}

FragmentAnalysis ImpactProtocol::fragments(const Simulation& sim) const {
  return analyze_fragments(fragment_input(sim), fines_sieve_);
}

RunStatus ImpactProtocol::status() const {
  if (finished_ || last_sim_ == nullptr) return status_;
  // Stopped from outside (end_time, max_steps): broken or not by the state reached.
  return breakage_status(fragments(*last_sim_));
}

RunStatus ImpactProtocol::breakage_status(const FragmentAnalysis& a) const {
  return a.largest_mass_fraction < s_.broken_largest_fraction ? RunStatus::failure
                                                              : RunStatus::no_failure;
}

std::pair<std::size_t, double> ImpactProtocol::largest_live_fragment(const FragmentAnalysis& a,
                                                                     const Simulation& sim) {
  // Debris removed after an earlier impact is kinematic and lies where it stopped.
  std::vector<double> live_mass(a.fragments.size(), 0.0);
  for (std::size_t i = 0; i < sim.particles.size(); ++i)
    if (!sim.particles.kinematic[i]) live_mass[a.fragment_of[i]] += sim.particles.mass[i];
  const auto largest = std::max_element(live_mass.begin(), live_mass.end());
  return {static_cast<std::size_t>(largest - live_mass.begin()), *largest};
}

void ImpactProtocol::after_step(const Simulation& sim) {
  last_sim_ = &sim;
  const GeometryEntry& plate = sim.geometry[plate_];
  const double force = -plate.reaction_force.dot(plate.plate->normal);
  force_sum_ += force;
  ++accumulated_;
  if (plate.contacts > 0) {
    if (first_contact_ < 0.0) first_contact_ = sim.time();
    last_contact_ = sim.time();
  }
  if (force > max_force_) {
    max_force_ = force;
    time_of_max_force_ = sim.time();
  }
  if (sim.time() + 1e-12 * s_.sample_every >= next_sample_) {
    take_sample(sim);
    // The next sample time after now (a step longer than sample_every samples every step).
    while (next_sample_ <= sim.time() + 1e-12 * s_.sample_every) next_sample_ += s_.sample_every;
  }
}

bool ImpactProtocol::fragments_separating(const Simulation& sim) const {
  const FragmentAnalysis a = fragments(sim);
  std::vector<Vec3> momentum(a.fragments.size(), Vec3::Zero());
  for (std::size_t i = 0; i < sim.particles.size(); ++i)
    momentum[a.fragment_of[i]] += sim.particles.mass[i] * sim.particles.velocity[i];
  // Away from the plate is −d; a fragment at rest counts as separated.
  return std::all_of(momentum.begin(), momentum.end(),
                     [&](const Vec3& m) { return m.dot(direction_) <= 0.0; });
}

namespace {

void write_impact_header(std::ostream& out) {
  out << "time_s,plate_force_N,plate_contacts,kinetic_energy_J,bond_energy_J,bonds_broken,"
         "velocity_towards_plate_m_per_s\n";
}

void write_impact_row(std::ostream& out, const ImpactSample& c) {
  out << c.time << ',' << c.force << ',' << c.contacts << ',' << c.kinetic_energy << ','
      << c.bond_energy << ',' << c.broken << ',' << c.normal_velocity << '\n';
}

}  // namespace

void ImpactProtocol::take_sample(const Simulation& sim) {
  ImpactSample c{};
  c.time = sim.time();
  c.force = force_sum_ / static_cast<double>(std::max<std::size_t>(accumulated_, 1));
  c.contacts = sim.geometry[plate_].contacts;
  c.kinetic_energy = sim.kinetic_energy();
  c.bond_energy = sim.bond_energy();
  c.broken = sim.breaks.size();
  // The launched spheres only (removed debris is at rest): their centre-of-mass velocity.
  c.normal_velocity = sim.linear_momentum().dot(direction_) / launched_mass_;
  samples_.push_back(c);
  if (csv_) {
    write_impact_row(*csv_, c);
    csv_->flush();
    if (!*csv_) throw IoError(csv_file_);
  }
  force_sum_ = 0.0;
  accumulated_ = 0;

  // At rest: below the energy share for separation_time (a sphere is nearly at rest for a moment
  // at its deepest overlap, too).
  if (c.kinetic_energy > s_.rest_energy_fraction * impact_energy())
    resting_since_ = -1.0;
  else if (resting_since_ < 0.0)
    resting_since_ = c.time;
  if (first_contact_ >= 0.0 && !finished_ && !relaunch_) {
    if (resting_since_ >= 0.0 && c.time - resting_since_ >= s_.separation_time)
      end_impact(sim, "at_rest");
    else if (c.contacts == 0 && c.time - last_contact_ >= s_.separation_time &&
             fragments_separating(sim))
      end_impact(sim, "rebound");
  }
  if (!finished_ && c.time >= s_.max_time) {
    // The impact in progress, if it touched, ends here with the run.
    if (!relaunch_ && first_contact_ >= 0.0) end_impact(sim, "max_time");
    relaunch_ = false;
    finished_ = true;
    stop_reason_ = "max_time";
  }
  if (finished_) status_ = breakage_status(fragments(sim));
}

void ImpactProtocol::end_impact(const Simulation& sim, const std::string& reason) {
  const FragmentAnalysis a = fragments(sim);
  ImpactResult r;
  r.launched_mass = launched_mass_;
  r.max_force = max_force_;
  r.time_of_max_force = time_of_max_force_;
  r.first_contact = first_contact_;
  r.last_contact = last_contact_;
  // The largest fragment among the launched spheres (not the debris of earlier impacts).
  const auto [largest, mass] = largest_live_fragment(a, sim);
  Vec3 momentum = Vec3::Zero();
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    if (a.fragment_of[i] == largest && !sim.particles.kinematic[i])
      momentum += sim.particles.mass[i] * sim.particles.velocity[i];
  }
  r.restitution = mass > 0.0 && s_.impact_speed > 0.0
                      ? -momentum.dot(direction_) / mass / s_.impact_speed
                      : 0.0;
  r.largest_fraction = launched_mass_ > 0.0 ? mass / launched_mass_ : 0.0;
  r.broken_bonds = sim.breaks.size() - breaks_at_launch_;
  r.stop_reason = reason;
  impacts_.push_back(r);
  if (impacts_.size() < static_cast<std::size_t>(s_.impacts) && reason != "max_time") {
    relaunch_ = true;  // the next before_step() launches the survivors again
  } else {
    finished_ = true;
    stop_reason_ = reason;
  }
}

double ImpactProtocol::planned_steps(const Simulation& sim) const {
  return s_.max_time / sim.dt;
}

double ImpactProtocol::progress(const Simulation& sim) const {
  return std::min(1.0, sim.time() / s_.max_time);
}

std::string ImpactProtocol::progress_note(const Simulation&) const {
  std::string note =
      "impact " + std::to_string(impacts_.size() + 1) + " of " + std::to_string(s_.impacts);
  note += first_contact_ >= 0.0 ? ", in contact since t = " + format_number(first_contact_) + " s"
                                : ", in flight";
  return note;
}

std::string ImpactProtocol::progress_bound() const {
  return "max_time " + format_number(s_.max_time) + " s; separation or rest stops it earlier";
}

void ImpactProtocol::open_outputs(OutputDirectory& out, const Simulation&) {
  csv_file_ = out.file("impact.csv").string();
  csv_ = std::make_unique<std::ofstream>(csv_file_);
  csv_->precision(12);
  write_impact_header(*csv_);
  for (const auto& c : samples_) write_impact_row(*csv_, c);
  csv_->flush();
  if (!*csv_) throw IoError(csv_file_);
}

void ImpactProtocol::save_state(StateWriter& out) const {
  for (double v : {next_sample_, force_sum_, max_force_, time_of_max_force_, first_contact_,
                   last_contact_, resting_since_, launched_mass_})
    out.put(v);
  out.put<std::uint64_t>(breaks_at_launch_);
  out.put<std::uint8_t>(relaunch_ ? 1 : 0);
  out.put<std::uint64_t>(impacts_.size());
  for (const ImpactResult& r : impacts_) {
    for (double v : {r.launched_mass, r.max_force, r.time_of_max_force, r.first_contact,
                     r.last_contact, r.restitution, r.largest_fraction})
      out.put(v);
    out.put<std::uint64_t>(r.broken_bonds);
    out.put(r.stop_reason);
  }
  out.put<std::uint64_t>(accumulated_);
  out.put<std::uint8_t>(finished_ ? 1 : 0);
  out.put(status_);
  out.put(stop_reason_);
  out.put<std::uint64_t>(samples_.size());
  for (const ImpactSample& c : samples_) {
    for (double v : {c.time, c.force, c.kinetic_energy, c.bond_energy, c.normal_velocity})
      out.put(v);
    out.put<std::uint64_t>(c.contacts);
    out.put<std::uint64_t>(c.broken);
  }
}

void ImpactProtocol::restore_state(StateReader& in) {
  for (double* v : {&next_sample_, &force_sum_, &max_force_, &time_of_max_force_, &first_contact_,
                    &last_contact_, &resting_since_, &launched_mass_})
    in.get(*v);
  breaks_at_launch_ = in.get<std::uint64_t>();
  relaunch_ = in.get<std::uint8_t>() != 0;
  const auto n_impacts = in.get<std::uint64_t>();
  impacts_.clear();
  for (std::uint64_t k = 0; k < n_impacts; ++k) {
    ImpactResult r;
    for (double* v : {&r.launched_mass, &r.max_force, &r.time_of_max_force, &r.first_contact,
                      &r.last_contact, &r.restitution, &r.largest_fraction})
      in.get(*v);
    r.broken_bonds = in.get<std::uint64_t>();
    in.get(r.stop_reason);
    impacts_.push_back(std::move(r));
  }
  accumulated_ = in.get<std::uint64_t>();
  finished_ = in.get<std::uint8_t>() != 0;
  in.get(status_);
  in.get(stop_reason_);
  const auto n = in.get<std::uint64_t>();
  samples_.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    ImpactSample c{};
    for (double* v : {&c.time, &c.force, &c.kinetic_energy, &c.bond_energy, &c.normal_velocity})
      in.get(*v);
    c.contacts = in.get<std::uint64_t>();
    c.broken = in.get<std::uint64_t>();
    samples_.push_back(c);
  }
}

namespace {

/// impact_force.png and .svg: plate force and kinetic energy against time; false without gnuplot.
bool plot_impact(const fs::path& csv, const fs::path& png, const fs::path& svg,
                 const std::string& title) {
  GnuplotPlot plot(png, title, csv, svg);
  if (!plot.ok()) return false;
  std::fprintf(plot.script(),
               "set xlabel 'time (ms)'\nset ylabel 'plate force (N)'\n"
               "set y2label 'kinetic energy (mJ)'\nset y2tics\nset ytics nomirror\nset grid\n"
               "set key top right\n"
               "plot %s every ::1 using ($1*1e3):2 with lines lw 2 title 'plate force', "
               "'' every ::1 using ($1*1e3):($4*1e3) axes x1y2 with lines lw 2 dt 2 "
               "title 'kinetic energy'\n",
               plot.data().c_str());
  return plot.finish();
}

}  // namespace

Json ImpactProtocol::finish(OutputDirectory& out_dir, const Simulation& sim) {
  if (!csv_) open_outputs(out_dir, sim);
  csv_->close();
  // A run stopped from outside (end_time, max_steps, wall time) ends its impact in progress.
  if (!relaunch_ && first_contact_ >= 0.0 &&
      (impacts_.empty() || impacts_.back().first_contact != first_contact_))
    end_impact(sim, "stopped");
  if (impacts_.empty())
    throw RunError(sim.steps(), "the pellet never reached the plate (stopped at t = " +
                                    format_number(sim.time()) + " s); raise /protocol/max_time");
  const FragmentAnalysis a = fragments(sim);
  const auto impact_json = [&](const ImpactResult& r) {
    return Json{{"launched_mass_kg", r.launched_mass},
                {"impact_energy_J", 0.5 * r.launched_mass * s_.impact_speed * s_.impact_speed},
                {"max_contact_force_N", r.max_force},
                {"time_of_max_contact_force_s", r.time_of_max_force},
                {"first_contact_time_s", r.first_contact},
                {"contact_duration_s", r.last_contact - r.first_contact},
                {"restitution_largest_fragment", r.restitution},
                {"largest_fragment_of_launched_mass", r.largest_fraction},
                {"bonds_broken", r.broken_bonds},
                {"stop_reason", r.stop_reason}};
  };
  const ImpactResult& first = impacts_.front();
  Json chain = Json::array();
  for (const ImpactResult& r : impacts_) chain.push_back(impact_json(r));
  Json result = {{"protocol", "impact"},
                 {"orientation", orientation_name(s_.orientation)},
                 {"impact_direction", {direction_.x(), direction_.y(), direction_.z()}},
                 {"impact_velocity_m_per_s", s_.impact_speed},
                 {"impact_energy_J", 0.5 * total_mass_ * s_.impact_speed * s_.impact_speed},
                 {"mass_specific_impact_energy_J_per_kg", 0.5 * s_.impact_speed * s_.impact_speed},
                 {"pellet_mass_kg", total_mass_},
                 {"max_contact_force_N", first.max_force},
                 {"time_of_max_contact_force_s", first.time_of_max_force},
                 {"first_contact_time_s", first.first_contact},
                 {"contact_duration_s", first.last_contact - first.first_contact},
                 {"restitution_largest_fragment", first.restitution},
                 {"kinetic_energy_end_to_impact",  // over the impact energy of the last launch
                  impact_energy() > 0.0 ? sim.kinetic_energy() / impact_energy() : 0.0},
                 {"largest_fragment_mass_fraction", a.largest_mass_fraction},
                 {"broken", breakage_status(a) == RunStatus::failure},
                 {"broken_largest_fraction", s_.broken_largest_fraction},
                 {"impacts_requested", s_.impacts},
                 {"impacts", chain},
                 {"samples", samples_.size()},
                 {"file", "impact.csv"}};
  if (s_.drop_height) result["drop_height_m"] = *s_.drop_height;
  const bool plotted =
      !samples_.empty() &&
      plot_impact(csv_file_, out_dir.file("impact_force.png"), out_dir.file("impact_force.svg"),
                  std::string("impact at ") + format_number(s_.impact_speed) + " m/s, " +
                      orientation_name(s_.orientation) + ", " +
                      std::to_string(sim.particles.size()) + " spheres");
  result["plot"] = plotted ? Json("impact_force.png") : Json(nullptr);
  return result;
}

}  // namespace pelletdem
