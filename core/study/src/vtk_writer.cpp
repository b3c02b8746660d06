// SPDX-License-Identifier: MIT
#include "pelletdem/vtk_writer.hpp"

#include <cstdio>
#include <fstream>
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
                         const std::vector<std::size_t>* fragment_of) {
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
  vector_array(out, "velocity", p.velocity);
  vector_array(out, "angular_velocity", p.angular_velocity);
  vector_array(out, "force", p.force);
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

void write_bonds_vtp(const std::filesystem::path& file, const ParticleStore& p,
                     const BondStore& bonds, const std::vector<FailureMode>& modes,
                     const std::vector<std::uint8_t>& debris) {
  std::ofstream out(file);
  out.precision(17);
  const std::size_t n = bonds.size();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << p.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\""
      << n << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << "      <Points>\n";
  vector_array(out, "position", p.position);
  out << "      </Points>\n"
      << "      <CellData Scalars=\"state\">\n"
      << "        <DataArray type=\"Int32\" Name=\"state\" format=\"ascii\">\n";
  for (std::size_t b = 0; b < n; ++b) {
    const bool removed = b < debris.size() && debris[b] != 0;
    out << "          " << (removed ? 2 : static_cast<int>(bonds.intact()[b])) << '\n';
  }
  out << "        </DataArray>\n";
  for (std::size_t m = 0; m < modes.size() && m < bonds.failure_modes(); ++m) {
    out << "        <DataArray type=\"Float64\" Name=\"ratio_" << modes[m].name
        << "\" format=\"ascii\">\n";
    const double* ratio = bonds.ratio(m);
    for (std::size_t b = 0; b < n; ++b) out << "          " << ratio[b] << '\n';
    out << "        </DataArray>\n";
  }
  out << "      </CellData>\n"
      << "      <Lines>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t b = 0; b < n; ++b)
    out << "          " << bonds.first[b] << ' ' << bonds.second[b] << '\n';
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t b = 0; b < n; ++b) out << "          " << 2 * (b + 1) << '\n';
  out << "        </DataArray>\n"
      << "      </Lines>\n"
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
  const std::vector<std::size_t> fragment_of =
      analyze_fragments(fragment_input(sim), 0.0).fragment_of;
  char name[64];
  const auto number = static_cast<unsigned long long>(written_++);
  std::snprintf(name, sizeof name, "particles_%06llu.vtp", number);
  write_particles_vtp(dir_.file(name), sim.particles, &fragment_of);
  entries_.emplace_back(time, name);
  write_pvd(dir_.file("particles.pvd"), entries_);
  if (sim.bonds_created()) {
    std::snprintf(name, sizeof name, "bonds_%06llu.vtp", number);
    write_bonds_vtp(dir_.file(name), sim.particles, sim.bonds, modes_,
                    sim.bond_removed_with_debris());
    bond_entries_.emplace_back(time, name);
    write_pvd(dir_.file("bonds.pvd"), bond_entries_);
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
  save_entries(entries_, out);
  save_entries(bond_entries_, out);
  out.put(written_);
}

void VtkSeries::restore_state(StateReader& in) {
  for (auto* list : {&entries_, &bond_entries_}) {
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
}

}  // namespace pelletdem
