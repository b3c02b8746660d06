// SPDX-License-Identifier: MIT
#include "pelletdem/packing_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"
#include "pelletdem/neighbor_list.hpp"

namespace pelletdem {
namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && ptr == end && std::isfinite(v);
}

}  // namespace

std::vector<Sphere> read_packing_csv(const std::filesystem::path& file, const std::string& pointer,
                                     std::optional<double> overlap_tolerance,
                                     std::vector<std::uint64_t>* ids) {
  const std::string name = file.filename().string();
  std::ifstream in(file);
  if (!in) throw InputError(pointer, "cannot open packing file " + file.string());
  std::string line;
  std::size_t line_no = 0;
  std::array<int, 4> col{-1, -1, -1, -1};  // x y z r
  bool seen_id = false;
  int id_col = -1;
  std::size_t n_cols = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split_csv(line);
    n_cols = cells.size();
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& h = cells[c];
      const int idx = h == "x" ? 0 : h == "y" ? 1 : h == "z" ? 2 : h == "r" ? 3 : -1;
      // A repeated column is an error: the last one would otherwise win silently.
      if ((idx >= 0 && col[static_cast<std::size_t>(idx)] >= 0) || (h == "id" && seen_id))
        throw InputError(
            pointer, name + " line " + std::to_string(line_no) + ": duplicate column '" + h + "'");
      seen_id = seen_id || h == "id";
      if (h == "id") id_col = static_cast<int>(c);
      if (idx >= 0)
        col[static_cast<std::size_t>(idx)] = static_cast<int>(c);
      else if (h != "id")
        throw InputError(pointer, name + " line " + std::to_string(line_no) + ": unknown column '" +
                                      h + "' (expected x,y,z,r and optional id)");
    }
    break;
  }
  for (int c : col) {
    if (c < 0)
      throw InputError(pointer, name + " line " + std::to_string(line_no) +
                                    ": header must name the columns x,y,z,r");
  }
  static const char* kNames[] = {"x", "y", "z", "r"};
  std::vector<Sphere> spheres;
  std::vector<std::uint64_t> row_ids;
  std::unordered_map<std::uint64_t, std::size_t> id_line;  // id -> line of its first use
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split_csv(line);
    const std::string where = name + " line " + std::to_string(line_no) + ": ";
    if (cells.size() != n_cols) {
      throw InputError(pointer, where + "expected " + std::to_string(n_cols) + " columns, found " +
                                    std::to_string(cells.size()));
    }
    std::array<double, 4> v{};
    for (std::size_t k = 0; k < 4; ++k) {
      const std::string& cell = cells[static_cast<std::size_t>(col[k])];
      if (!parse_double(cell, v[k]))
        throw InputError(pointer, where + "bad number '" + cell + "' in column " + kNames[k]);
    }
    if (!(v[3] > 0.0)) throw InputError(pointer, where + "radius must be > 0");
    spheres.push_back(Sphere{Vec3(v[0], v[1], v[2]), v[3]});
    if (id_col >= 0) {
      const std::string& cell = cells[static_cast<std::size_t>(id_col)];
      std::uint64_t id = 0;
      const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), id);
      if (cell.empty() || ec != std::errc() || ptr != cell.data() + cell.size())
        throw InputError(pointer, where + "bad id '" + cell + "' (a non-negative integer)");
      const auto [it, fresh] = id_line.emplace(id, line_no);
      if (!fresh) {
        throw InputError(pointer, where + "id " + cell + " repeats line " +
                                      std::to_string(it->second) + " (ids must be unique)");
      }
      row_ids.push_back(id);
    }
  }
  if (spheres.empty()) throw InputError(pointer, name + ": no spheres in file");

  if (overlap_tolerance) {
    ParticleStore store;
    for (const auto& s : spheres) store.add(ParticleInit{s.position, s.radius}, 1.0);
    NeighborList list;
    list.rebuild(store, {});
    for (std::size_t k = 0; k < list.size(); ++k) {
      const Index i = list.first[k], j = list.second[k];
      const double overlap =
          store.radius[i] + store.radius[j] - (store.position[j] - store.position[i]).norm();
      if (overlap > *overlap_tolerance * std::min(store.radius[i], store.radius[j])) {
        throw InputError(pointer, name + ": spheres " + std::to_string(i + 1) + " and " +
                                      std::to_string(j + 1) + " (data rows) overlap by " +
                                      format_number(overlap) + " m, more than the tolerance");
      }
    }
  }
  if (ids) *ids = std::move(row_ids);
  return spheres;
}

void write_packing_csv(const std::filesystem::path& file, const std::vector<Sphere>& spheres) {
  std::ofstream out(file);
  out.precision(17);
  out << "x,y,z,r,id\n";
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const auto& s = spheres[i];
    out << s.position.x() << ',' << s.position.y() << ',' << s.position.z() << ',' << s.radius
        << ',' << i << '\n';
  }
  if (!out) throw IoError(file.string());
}

}  // namespace pelletdem
