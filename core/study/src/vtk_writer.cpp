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

namespace pelletdem {
namespace {

void vector_array(std::ofstream& out, const char* name, const std::vector<Vec3>& v) {
  out << "        <DataArray type=\"Float64\" Name=\"" << name
      << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& x : v) out << "          " << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  out << "        </DataArray>\n";
}

}  // namespace

void write_particles_vtp(const std::filesystem::path& file, const ParticleStore& p,
                         const std::vector<std::size_t>* fragment_of,
                         const std::vector<std::uint8_t>* debris) {
  std::ofstream out(file);
  out.precision(17);
  const std::size_t n = p.size();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << "      <Points>\n";
  vector_array(out, "position", p.position);
  out << "      </Points>\n"
      << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
      << "        <DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">\n";
  for (auto id : p.id) out << "          " << id << '\n';
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (double r : p.radius) out << "          " << r << '\n';
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Float64\" Name=\"mass\" format=\"ascii\">\n";
  for (double m : p.mass) out << "          " << m << '\n';
  out << "        </DataArray>\n";
  if (fragment_of != nullptr) {
    out << "        <DataArray type=\"Int64\" Name=\"fragment\" format=\"ascii\">\n";
    for (std::size_t f : *fragment_of) out << "          " << f << '\n';
    out << "        </DataArray>\n";
  }
  if (debris != nullptr) {
    out << "        <DataArray type=\"UInt8\" Name=\"debris\" format=\"ascii\">\n";
    for (std::uint8_t d : *debris) out << "          " << static_cast<int>(d) << '\n';
    out << "        </DataArray>\n";
  }
  vector_array(out, "velocity", p.velocity);
  vector_array(out, "angular_velocity", p.angular_velocity);
  vector_array(out, "force", p.force);
  vector_array(out, "torque", p.torque);
  out << "      </PointData>\n"
      << "      <Verts>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << "          " << i << '\n';
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << "          " << i + 1 << '\n';
  out << "        </DataArray>\n"
      << "      </Verts>\n"
      << "    </Piece>\n"
      << "  </PolyData>\n"
      << "</VTKFile>\n";
  if (!out) throw IoError(file.string());
}

namespace {

template <class T>
void scalar_array(std::ofstream& out, const char* type, const std::string& name,
                  const std::vector<T>& v) {
  out << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (const T& x : v) out << "          " << +x << '\n';
  out << "        </DataArray>\n";
}

}  // namespace

void write_bonds_vtp(const std::filesystem::path& file, const ParticleStore& p,
                     const BondStore& bonds, const std::vector<FailureMode>& modes,
                     const std::vector<std::uint8_t>& debris) {
  std::ofstream out(file);
  out.precision(17);
  // The line set: the bonds not broken (intact, or removed whole with debris).
  std::vector<std::size_t> kept;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const bool removed = b < debris.size() && debris[b] != 0;
    if (removed || bonds.intact()[b] != 0) kept.push_back(b);
  }
  const std::size_t n = kept.size();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << p.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\""
      << n << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << "      <Points>\n";
  vector_array(out, "position", p.position);
  out << "      </Points>\n"
      << "      <CellData Scalars=\"state\">\n";
  std::vector<int> state(n);
  std::vector<std::uint64_t> id_first(n), id_second(n);
  std::vector<double> axial(n), shear(n), twist(n), bend_first(n), bend_second(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t b = kept[k];
    const bool removed = b < debris.size() && debris[b] != 0;
    state[k] = removed ? 2 : 1;
    const Index i = bonds.first[b], j = bonds.second[b];
    id_first[k] = p.id[i];
    id_second[k] = p.id[j];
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
  scalar_array(out, "Int32", "state", state);
  scalar_array(out, "Int64", "particle_id_first", id_first);
  scalar_array(out, "Int64", "particle_id_second", id_second);
  scalar_array(out, "Float64", "axial_force_N", axial);
  scalar_array(out, "Float64", "shear_force_N", shear);
  scalar_array(out, "Float64", "twisting_moment_Nm", twist);
  scalar_array(out, "Float64", "bending_moment_first_Nm", bend_first);
  scalar_array(out, "Float64", "bending_moment_second_Nm", bend_second);
  for (std::size_t m = 0; m < modes.size() && m < bonds.failure_modes(); ++m) {
    const double* ratio = bonds.ratio(m);
    std::vector<double> r(n);
    for (std::size_t k = 0; k < n; ++k) r[k] = ratio[kept[k]];
    scalar_array(out, "Float64", "ratio_" + modes[m].name, r);
  }
  out << "      </CellData>\n"
      << "      <Lines>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t b : kept)
    out << "          " << bonds.first[b] << ' ' << bonds.second[b] << '\n';
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) out << "          " << 2 * (k + 1) << '\n';
  out << "        </DataArray>\n"
      << "      </Lines>\n"
      << "    </Piece>\n"
      << "  </PolyData>\n"
      << "</VTKFile>\n";
  if (!out) throw IoError(file.string());
}

void write_broken_bonds_vtp(const std::filesystem::path& file,
                            const std::vector<BreakRecord>& breaks,
                            const std::vector<FailureMode>& modes) {
  std::ofstream out(file);
  out.precision(17);
  const std::size_t n = breaks.size();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << "      <Points>\n";
  std::vector<Vec3> where(n);
  std::vector<double> time(n);
  std::vector<std::uint64_t> id_first(n), id_second(n), step(n);
  std::vector<int> mode_flags(n);
  for (std::size_t k = 0; k < n; ++k) {
    where[k] = breaks[k].midpoint;
    time[k] = breaks[k].time;
    step[k] = breaks[k].step;
    id_first[k] = breaks[k].id_first;
    id_second[k] = breaks[k].id_second;
    mode_flags[k] = breaks[k].event.modes;
  }
  vector_array(out, "position", where);
  out << "      </Points>\n"
      << "      <PointData Scalars=\"break_time_s\">\n";
  scalar_array(out, "Float64", "break_time_s", time);
  scalar_array(out, "Int64", "break_step", step);
  scalar_array(out, "Int64", "particle_id_first", id_first);
  scalar_array(out, "Int64", "particle_id_second", id_second);
  scalar_array(out, "Int32", "modes", mode_flags);
  for (std::size_t m = 0; m < modes.size(); ++m) {
    std::vector<double> measure(n), limit(n);
    for (std::size_t k = 0; k < n; ++k) {
      measure[k] = breaks[k].event.measure[m];
      limit[k] = breaks[k].event.limit[m];
    }
    scalar_array(out, "Float64", modes[m].name + "_" + modes[m].unit, measure);
    scalar_array(out, "Float64", modes[m].name + "_limit_" + modes[m].unit, limit);
  }
  out << "      </PointData>\n"
      << "      <Verts>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) out << "          " << k << '\n';
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) out << "          " << k + 1 << '\n';
  out << "        </DataArray>\n"
      << "      </Verts>\n"
      << "    </Piece>\n"
      << "  </PolyData>\n"
      << "</VTKFile>\n";
  if (!out) throw IoError(file.string());
}

void write_plates_vtp(const std::filesystem::path& file, const Simulation& sim) {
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
  std::vector<std::size_t> plates;
  for (std::size_t g = 0; g < sim.geometry.size(); ++g)
    if (sim.geometry[g].plate) plates.push_back(g);
  std::vector<Vec3> corners;
  std::vector<Vec3> force;
  std::vector<double> overlap;
  std::vector<std::int64_t> index, contacts;
  for (std::size_t g : plates) {
    const GeometryEntry& e = sim.geometry[g];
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
  std::ofstream out(file);
  out.precision(17);
  const std::size_t n = plates.size();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << corners.size()
      << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" << n
      << "\">\n"
      << "      <Points>\n";
  vector_array(out, "position", corners);
  out << "      </Points>\n"
      << "      <CellData Vectors=\"reaction_force_N\">\n";
  scalar_array(out, "Int64", "geometry_index", index);
  vector_array(out, "reaction_force_N", force);
  scalar_array(out, "Float64", "max_overlap_m", overlap);
  scalar_array(out, "Int64", "contacts", contacts);
  out << "      </CellData>\n"
      << "      <Polys>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k)
    out << "          " << 4 * k << ' ' << 4 * k + 1 << ' ' << 4 * k + 2 << ' ' << 4 * k + 3
        << '\n';
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) out << "          " << 4 * (k + 1) << '\n';
  out << "        </DataArray>\n"
      << "      </Polys>\n"
      << "    </Piece>\n"
      << "  </PolyData>\n"
      << "</VTKFile>\n";
  if (!out) throw IoError(file.string());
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
  write_particles_vtp(dir_.file(name), sim.particles, &fragments.fragment_of, &debris);
  entries_.emplace_back(time, name);
  write_pvd(dir_.file("particles.pvd"), entries_);
  if (sim.bonds_created()) {
    std::snprintf(name, sizeof name, "bonds_%06llu.vtp", number);
    write_bonds_vtp(dir_.file(name), sim.particles, sim.bonds, modes_,
                    sim.bond_removed_with_debris());
    bond_entries_.emplace_back(time, name);
    write_pvd(dir_.file("bonds.pvd"), bond_entries_);
    std::snprintf(name, sizeof name, "broken_bonds_%06llu.vtp", number);
    write_broken_bonds_vtp(dir_.file(name), sim.breaks, modes_);
    broken_entries_.emplace_back(time, name);
    write_pvd(dir_.file("broken_bonds.pvd"), broken_entries_);
  }
  if (std::any_of(sim.geometry.begin(), sim.geometry.end(),
                  [](const GeometryEntry& g) { return g.plate.has_value(); })) {
    std::snprintf(name, sizeof name, "plates_%06llu.vtp", number);
    write_plates_vtp(dir_.file(name), sim);
    plate_entries_.emplace_back(time, name);
    write_pvd(dir_.file("plates.pvd"), plate_entries_);
  }
}

void VtkSeries::drop_odd_frames() {
  const auto thin = [&](std::vector<std::pair<double, std::string>>& list, const char* pvd) {
    if (list.empty()) return;
    std::vector<std::pair<double, std::string>> kept;
    for (std::size_t k = 0; k < list.size(); ++k) {
      if (k % 2 == 0) {
        kept.push_back(std::move(list[k]));
      } else {
        std::error_code ec;  // a frame already gone (a resumed run thinning again) is fine
        std::filesystem::remove(dir_.path() / list[k].second, ec);
      }
    }
    list = std::move(kept);
    write_pvd(dir_.file(pvd), list);
  };
  thin(entries_, "particles.pvd");
  thin(bond_entries_, "bonds.pvd");
  thin(broken_entries_, "broken_bonds.pvd");
  thin(plate_entries_, "plates.pvd");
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
}

}  // namespace pelletdem
