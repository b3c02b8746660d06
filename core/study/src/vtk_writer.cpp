// SPDX-License-Identifier: MIT
#include "pelletdem/vtk_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "pelletdem/error.hpp"
#include "pelletdem/fragments.hpp"
#include "pelletdem/simulation.hpp"
#include "pelletdem/vtp_file.hpp"

namespace pelletdem {
namespace {

template <class T>
std::vector<std::int64_t> as_int64(const std::vector<T>& v) {
  return std::vector<std::int64_t>(v.begin(), v.end());
}

/// Connectivity and offsets of cells of `per_cell` consecutive points each (verts: 1).
void consecutive_cells(VtpFile& out, std::size_t cells, std::size_t per_cell) {
  std::vector<std::int64_t> connectivity(cells * per_cell), offsets(cells);
  for (std::size_t k = 0; k < connectivity.size(); ++k)
    connectivity[k] = static_cast<std::int64_t>(k);
  for (std::size_t k = 0; k < cells; ++k)
    offsets[k] = static_cast<std::int64_t>(per_cell * (k + 1));
  out.array("connectivity", connectivity);
  out.array("offsets", offsets);
}

}  // namespace

void write_particles_vtp(const std::filesystem::path& file, const ParticleStore& p,
                         const std::vector<std::size_t>* fragment_of,
                         const std::vector<std::uint8_t>* debris, VtkEncoding encoding) {
  VtpFile out(file, encoding);
  const std::size_t n = p.size();
  out.begin_piece(n, n, 0, 0);
  out.points(p.position);
  out.open("PointData", "Scalars=\"radius\" Vectors=\"velocity\"");
  out.array("id", as_int64(p.id));
  out.array("radius", p.radius);
  out.array("mass", p.mass);
  if (fragment_of != nullptr) out.array("fragment", as_int64(*fragment_of));
  if (debris != nullptr) out.array("debris", as_int64(*debris), "UInt8");
  out.array("velocity", p.velocity);
  out.array("angular_velocity", p.angular_velocity);
  if (p.tracks_orientation()) out.array("orientation", p.orientation);
  out.array("force", p.force);
  out.array("torque", p.torque);
  out.close("PointData");
  out.open("Verts");
  consecutive_cells(out, n, 1);
  out.close("Verts");
  out.finish();
}

void write_bonds_vtp(const std::filesystem::path& file, const ParticleStore& p,
                     const BondStore& bonds, const BondModel& model,
                     const std::vector<FailureMode>& modes, const std::vector<std::uint8_t>& debris,
                     VtkEncoding encoding) {
  // The end loads come from the per-bond loads, which the run keeps for its frames.
  if (!bonds.loads_kept())
    throw std::logic_error("bond frame requested without the per-bond loads kept");
  // The line set: the bonds not broken (intact, or removed whole with debris).
  std::vector<std::size_t> kept;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const bool removed = b < debris.size() && debris[b] != 0;
    if (removed || bonds.intact()[b] != 0) kept.push_back(b);
  }
  const std::size_t n = kept.size();
  std::vector<std::int64_t> state(n), id_first(n), id_second(n), ends(2 * n), offsets(n);
  std::vector<double> axial(n), shear(n), twist(n), bend_first(n), bend_second(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t b = kept[k];
    const bool removed = b < debris.size() && debris[b] != 0;
    state[k] = removed ? 2 : 1;
    const Index i = bonds.first[b], j = bonds.second[b];
    id_first[k] = static_cast<std::int64_t>(p.id[i]);
    id_second[k] = static_cast<std::int64_t>(p.id[j]);
    ends[2 * k] = static_cast<std::int64_t>(i);
    ends[2 * k + 1] = static_cast<std::int64_t>(j);
    offsets[k] = static_cast<std::int64_t>(2 * (k + 1));
    // End loads in the bond's axis n (first → second centre): tension positive.
    const Vec3 d = p.position[j] - p.position[i];
    const double len = d.norm();
    const Vec3 axis = len > 0.0 ? Vec3(d / len) : Vec3::UnitZ();
    const Vec3& f = bonds.force_on_first[b];
    axial[k] = f.dot(axis);
    shear[k] = (f - axial[k] * axis).norm();
    const Vec3& t1 = bonds.torque_on_first[b];
    const Vec3& t2 = bonds.torque_on_second[b];
    twist[k] = t1.dot(axis);
    bend_first[k] = (t1 - t1.dot(axis) * axis).norm();
    bend_second[k] = (t2 - t2.dot(axis) * axis).norm();
  }
  VtpFile out(file, encoding);
  out.begin_piece(p.size(), 0, n, 0);
  out.points(p.position);
  out.open("CellData", "Scalars=\"state\"");
  out.array("state", state, "Int32");
  out.array("particle_id_first", id_first);
  out.array("particle_id_second", id_second);
  out.array("axial_force_N", axial);
  out.array("shear_force_N", shear);
  out.array("twisting_moment_Nm", twist);
  out.array("bending_moment_first_Nm", bend_first);
  out.array("bending_moment_second_Nm", bend_second);
  std::vector<double> ratio;
  for (std::size_t m = 0; m < modes.size() && m < bonds.failure_modes(); ++m) {
    model.stress_ratios(bonds, m, ratio);
    if (ratio.size() != bonds.size())
      throw std::logic_error("the bond model gave " + std::to_string(ratio.size()) + " '" +
                             modes[m].name + "' ratios for " + std::to_string(bonds.size()) +
                             " bonds");
    std::vector<double> r(n);
    for (std::size_t k = 0; k < n; ++k) r[k] = ratio[kept[k]];
    out.array("ratio_" + modes[m].name, r);
  }
  out.close("CellData");
  out.open("Lines");
  out.array("connectivity", ends);
  out.array("offsets", offsets);
  out.close("Lines");
  out.finish();
}

void write_broken_bonds_vtp(const std::filesystem::path& file,
                            const std::vector<BreakRecord>& breaks,
                            const std::vector<FailureMode>& modes, VtkEncoding encoding) {
  const std::size_t n = breaks.size();
  std::vector<Vec3> where(n);
  std::vector<double> time(n);
  std::vector<std::int64_t> id_first(n), id_second(n), step(n), mode_flags(n);
  for (std::size_t k = 0; k < n; ++k) {
    where[k] = breaks[k].midpoint;
    time[k] = breaks[k].time;
    step[k] = static_cast<std::int64_t>(breaks[k].step);
    id_first[k] = static_cast<std::int64_t>(breaks[k].id_first);
    id_second[k] = static_cast<std::int64_t>(breaks[k].id_second);
    mode_flags[k] = breaks[k].event.modes;
  }
  VtpFile out(file, encoding);
  out.begin_piece(n, n, 0, 0);
  out.points(where);
  out.open("PointData", "Scalars=\"break_time_s\"");
  out.array("break_time_s", time);
  out.array("break_step", step);
  out.array("particle_id_first", id_first);
  out.array("particle_id_second", id_second);
  out.array("modes", mode_flags, "Int32");
  for (std::size_t m = 0; m < modes.size(); ++m) {
    std::vector<double> measure(n), limit(n);
    for (std::size_t k = 0; k < n; ++k) {
      measure[k] = breaks[k].event.measure[m];
      limit[k] = breaks[k].event.limit[m];
    }
    out.array(modes[m].name + "_" + modes[m].unit, measure);
    out.array(modes[m].name + "_limit_" + modes[m].unit, limit);
  }
  out.close("PointData");
  out.open("Verts");
  consecutive_cells(out, n, 1);
  out.close("Verts");
  out.finish();
}

void write_plates_vtp(const std::filesystem::path& file, const Simulation& sim,
                      VtkEncoding encoding) {
  // Each kernel plate as a square in its plane: centred on the particles' centroid projected
  // onto it, 1.25 times the particles' largest bounding-box extent on a side.
  const ParticleStore& p = sim.particles;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Vec3 centroid = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = lo.cwiseMin(p.position[i] - Vec3::Constant(p.radius[i]));
    hi = hi.cwiseMax(p.position[i] + Vec3::Constant(p.radius[i]));
    centroid += p.position[i];
  }
  if (p.size() > 0) centroid /= static_cast<double>(p.size());
  const double half = p.size() > 0 ? 0.625 * (hi - lo).maxCoeff() : 1e-3;
  std::vector<Vec3> corners, force;
  std::vector<double> overlap;
  std::vector<std::int64_t> index, contacts;
  for (std::size_t g = 0; g < sim.geometry.size(); ++g) {
    const GeometryEntry& e = sim.geometry[g];
    if (!e.plate) continue;
    const Vec3 nrm = e.plate->normal.normalized();
    const Vec3 centre = centroid - (centroid - e.plate->point).dot(nrm) * nrm;
    // Two in-plane directions: any vector not parallel to the normal, crossed twice.
    const Vec3 pick = std::abs(nrm.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 u = nrm.cross(pick).normalized(), v = nrm.cross(u);
    for (const auto& [a, b] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}})
      corners.push_back(centre + half * (a * u + b * v));
    force.push_back(e.reaction_force);
    overlap.push_back(e.max_overlap);
    index.push_back(static_cast<std::int64_t>(g));
    contacts.push_back(static_cast<std::int64_t>(e.contacts));
  }
  const std::size_t n = index.size();
  VtpFile out(file, encoding);
  out.begin_piece(corners.size(), 0, 0, n);
  out.points(corners);
  out.open("CellData", "Vectors=\"reaction_force_N\"");
  out.array("geometry_index", index);
  out.array("reaction_force_N", force);
  out.array("max_overlap_m", overlap);
  out.array("contacts", contacts);
  out.close("CellData");
  out.open("Polys");
  consecutive_cells(out, n, 4);
  out.close("Polys");
  out.finish();
}

namespace {

void write_pvd(const std::filesystem::path& file,
               const std::vector<std::pair<double, std::string>>& entries) {
  std::ofstream pvd(file);
  pvd.precision(12);
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, name] : entries) {
    pvd << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << name
        << "\"/>\n";
  }
  pvd << "  </Collection>\n</VTKFile>\n";
  pvd.flush();
  if (!pvd) throw IoError(file.string());
}

}  // namespace

void VtkSeries::write_frame(const Simulation& sim) {
  const double time = sim.time();
  const FragmentAnalysis fragments = analyze_fragments(fragment_input(sim), fines_sieve_);
  std::vector<std::uint8_t> debris(fragments.fragment_of.size());
  for (std::size_t i = 0; i < debris.size(); ++i)
    debris[i] = fragments.fragments[fragments.fragment_of[i]].sieve_size < fines_sieve_ ? 1 : 0;
  char name[64];
  const auto number = static_cast<unsigned long long>(written_++);
  std::snprintf(name, sizeof name, "particles_%06llu.vtp", number);
  write_particles_vtp(dir_.file(name), sim.particles, &fragments.fragment_of, &debris, encoding_);
  entries_.emplace_back(time, name);
  write_pvd(dir_.file("particles.pvd"), entries_);
  if (sim.bonds_created()) {
    std::snprintf(name, sizeof name, "bonds_%06llu.vtp", number);
    write_bonds_vtp(dir_.file(name), sim.particles, sim.bonds, *sim.bond_model, modes_,
                    sim.bond_removed_with_debris(), encoding_);
    bond_entries_.emplace_back(time, name);
    write_pvd(dir_.file("bonds.pvd"), bond_entries_);
    std::snprintf(name, sizeof name, "broken_bonds_%06llu.vtp", number);
    write_broken_bonds_vtp(dir_.file(name), sim.breaks, modes_, encoding_);
    broken_entries_.emplace_back(time, name);
    write_pvd(dir_.file("broken_bonds.pvd"), broken_entries_);
  }
  if (std::any_of(sim.geometry.begin(), sim.geometry.end(),
                  [](const GeometryEntry& g) { return g.plate.has_value(); })) {
    std::snprintf(name, sizeof name, "plates_%06llu.vtp", number);
    write_plates_vtp(dir_.file(name), sim, encoding_);
    plate_entries_.emplace_back(time, name);
    write_pvd(dir_.file("plates.pvd"), plate_entries_);
  }
  write_run_pvd();
}

void VtkSeries::write_run_pvd() {
  // One collection of every series, a part each (ParaView opens it as one multiblock dataset).
  const std::filesystem::path file = dir_.file("run.pvd");
  std::ofstream pvd(file);
  pvd.precision(12);
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  int part = 0;
  for (const auto* list : {&entries_, &bond_entries_, &broken_entries_, &plate_entries_}) {
    for (const auto& [t, name] : *list)
      pvd << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"" << part << "\" file=\""
          << name << "\"/>\n";
    ++part;
  }
  pvd << "  </Collection>\n</VTKFile>\n";
  pvd.flush();
  if (!pvd) throw IoError(file.string());
}

void VtkSeries::drop_odd_frames() {
  // The odd particle frames go; every other series keeps exactly the frames of the times the
  // particles keep (a bond series that began later, at bond creation, stays aligned).
  std::vector<double> kept_times;
  for (std::size_t k = 0; k < entries_.size(); k += 2) kept_times.push_back(entries_[k].first);
  const auto thin = [&](std::vector<std::pair<double, std::string>>& list, const char* pvd) {
    if (list.empty()) return;
    std::vector<std::pair<double, std::string>> kept;
    for (auto& entry : list) {
      if (std::find(kept_times.begin(), kept_times.end(), entry.first) != kept_times.end()) {
        kept.push_back(std::move(entry));
      } else {
        std::error_code ec;  // a frame already gone (a resumed run thinning again) is fine
        std::filesystem::remove(dir_.path() / entry.second, ec);
      }
    }
    list = std::move(kept);
    write_pvd(dir_.file(pvd), list);
  };
  thin(entries_, "particles.pvd");
  thin(bond_entries_, "bonds.pvd");
  thin(broken_entries_, "broken_bonds.pvd");
  thin(plate_entries_, "plates.pvd");
  write_run_pvd();
}

namespace {

void save_entries(const std::vector<std::pair<double, std::string>>& entries, StateWriter& out) {
  out.put<std::uint64_t>(entries.size());
  for (const auto& [t, name] : entries) {
    out.put(t);
    out.put(name);
  }
}

}  // namespace

void VtkSeries::save_state(StateWriter& out) const {
  for (const auto* list : {&entries_, &bond_entries_, &broken_entries_, &plate_entries_})
    save_entries(*list, out);
  out.put(written_);
}

void VtkSeries::restore_state(StateReader& in) {
  for (auto* list : {&entries_, &bond_entries_, &broken_entries_, &plate_entries_}) {
    list->clear();
    const auto n = in.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < n; ++k) {
      const double t = in.get<double>();
      std::string name;
      in.get(name);
      list->emplace_back(t, std::move(name));
    }
  }
  in.get(written_);
  if (!entries_.empty()) write_pvd(dir_.file("particles.pvd"), entries_);
  if (!bond_entries_.empty()) write_pvd(dir_.file("bonds.pvd"), bond_entries_);
  if (!broken_entries_.empty()) write_pvd(dir_.file("broken_bonds.pvd"), broken_entries_);
  if (!plate_entries_.empty()) write_pvd(dir_.file("plates.pvd"), plate_entries_);
  if (!entries_.empty()) write_run_pvd();
}

}  // namespace pelletdem
