// SPDX-License-Identifier: MIT
#include "pelletdem/lammps_data.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "pelletdem/error.hpp"

namespace pelletdem {
namespace {

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

bool parse_number(const std::string& s, double& v) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && ptr == end && std::isfinite(v);
}

bool parse_count(const std::string& s, std::uint64_t& v) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && ptr == end;
}

class Reader {
 public:
  Reader(const std::filesystem::path& file, std::string pointer)
      : name_(file.filename().string()), pointer_(std::move(pointer)) {}
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InputError(pointer_, name_ + " line " + std::to_string(line) + ": " + what);
  }
  double number(const std::vector<std::string>& w, std::size_t k, std::size_t line,
                const char* what) const {
    double v = 0.0;
    if (!parse_number(w[k], v)) fail(line, std::string(what) + " '" + w[k] + "' is not a number");
    return v;
  }
  std::uint64_t id(const std::vector<std::string>& w, std::size_t k, std::size_t line,
                   const char* what) const {
    std::uint64_t v = 0;
    if (!parse_count(w[k], v) || v == 0)
      fail(line, std::string(what) + " '" + w[k] + "' is not a positive integer");
    return v;
  }

 private:
  std::string name_, pointer_;
};

enum class AtomLayout { bpm_sphere, sphere };

}  // namespace

LammpsData read_lammps_data(const std::filesystem::path& file, const std::string& pointer,
                            double length_unit_m) {
  const Reader r(file, pointer);
  std::ifstream in(file);
  if (!in) throw InputError(pointer, "cannot open LAMMPS data file " + file.string());
  LammpsData out;
  std::optional<std::uint64_t> atoms_declared, bonds_declared;
  std::string section;  // empty: the header
  std::optional<AtomLayout> layout;
  std::vector<std::size_t> bond_lines;
  bool seen_atoms = false, seen_bonds = false;
  std::unordered_map<std::uint64_t, std::size_t> index_of;
  std::set<std::pair<std::uint64_t, std::uint64_t>> bonded;
  std::string line;
  std::size_t line_no = 0;
  std::getline(in, line);  // the first line is the title
  ++line_no;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    const std::string comment = hash == std::string::npos ? "" : line.substr(hash + 1);
    const auto w = words(line.substr(0, hash));
    if (w.empty()) continue;
    // A section keyword starts with a letter; a data line that does not parse is an error below.
    if (std::isalpha(static_cast<unsigned char>(w[0][0])) != 0) {
      section = w[0];
      for (std::size_t k = 1; k < w.size(); ++k) section += " " + w[k];
      if (section == "Atoms") {
        if (seen_atoms) r.fail(line_no, "a second Atoms section");
        seen_atoms = true;
        const auto style = words(comment);
        if (!style.empty()) {
          if (style[0] == "bpm/sphere")
            layout = AtomLayout::bpm_sphere;
          else if (style[0] == "sphere")
            layout = AtomLayout::sphere;
          else
            r.fail(line_no, "atom style '" + style[0] + "' is not read (bpm/sphere or sphere)");
        }
      } else if (section == "Bonds") {
        if (seen_bonds) r.fail(line_no, "a second Bonds section");
        seen_bonds = true;
      }
      continue;
    }
    if (section.empty()) {  // header: "N atoms", "N bonds", box bounds, type counts
      if (w.size() == 2 && w[1] == "atoms") atoms_declared = r.id(w, 0, line_no, "atom count");
      if (w.size() == 2 && w[1] == "bonds") {
        std::uint64_t n = 0;
        if (!parse_count(w[0], n)) r.fail(line_no, "bond count '" + w[0] + "' is not an integer");
        bonds_declared = n;
      }
      continue;
    }
    if (section == "Atoms") {
      if (!layout) {
        if (w.size() == 8 || w.size() == 11)
          layout = AtomLayout::bpm_sphere;
        else if (w.size() == 7 || w.size() == 10)
          layout = AtomLayout::sphere;
        else
          r.fail(line_no, std::to_string(w.size()) +
                              " columns: not the bpm/sphere (8, or 11 with image flags) or sphere "
                              "(7 or 10) layout; name it after Atoms, e.g. 'Atoms # bpm/sphere'");
      }
      const std::size_t first = *layout == AtomLayout::bpm_sphere ? 3 : 2;  // the diameter
      if (w.size() != first + 5 && w.size() != first + 8)
        r.fail(line_no, std::to_string(w.size()) + " columns, expected " +
                            std::to_string(first + 5) + " (or " + std::to_string(first + 8) +
                            " with image flags)");
      const std::uint64_t atom = r.id(w, 0, line_no, "atom-ID");
      const double diameter = r.number(w, first, line_no, "diameter");
      if (!(diameter > 0.0)) r.fail(line_no, "diameter must be > 0");
      const Vec3 x(r.number(w, first + 2, line_no, "x"), r.number(w, first + 3, line_no, "y"),
                   r.number(w, first + 4, line_no, "z"));
      if (!index_of.emplace(atom, out.spheres.size()).second)
        r.fail(line_no, "atom-ID " + std::to_string(atom) + " appears twice");
      out.spheres.push_back({length_unit_m * x, 0.5 * length_unit_m * diameter});
      out.ids.push_back(atom);
    } else if (section == "Bonds") {
      if (w.size() != 4)
        r.fail(line_no, std::to_string(w.size()) +
                            " columns, expected 4 (bond-ID bond-type "
                            "atom-1 atom-2)");
      const std::uint64_t a = r.id(w, 2, line_no, "atom-1"), b = r.id(w, 3, line_no, "atom-2");
      if (a == b) r.fail(line_no, "a bond of atom " + std::to_string(a) + " with itself");
      if (!bonded.emplace(std::min(a, b), std::max(a, b)).second)
        r.fail(line_no,
               "atoms " + std::to_string(a) + " and " + std::to_string(b) + " are bonded twice");
      out.bonds.emplace_back(a, b);
      bond_lines.push_back(line_no);
    }
  }
  if (!seen_atoms || out.spheres.empty()) r.fail(line_no, "no Atoms section with atoms");
  if (atoms_declared && *atoms_declared != out.spheres.size())
    r.fail(line_no, "the header declares " + std::to_string(*atoms_declared) +
                        " atoms, the Atoms "
                        "section has " +
                        std::to_string(out.spheres.size()));
  if (bonds_declared.value_or(0) != out.bonds.size())
    r.fail(line_no, "the header declares " + std::to_string(bonds_declared.value_or(0)) +
                        " bonds, the Bonds section has " + std::to_string(out.bonds.size()));
  for (std::size_t k = 0; k < out.bonds.size(); ++k) {
    for (const std::uint64_t atom : {out.bonds[k].first, out.bonds[k].second})
      if (!index_of.count(atom))
        r.fail(bond_lines[k], "the bond names atom-ID " + std::to_string(atom) +
                                  ", which is not in the Atoms section");
  }
  return out;
}

void write_lammps_data(const std::filesystem::path& file, const LammpsData& data,
                       const std::vector<double>& densities, double margin_m,
                       const std::string& title) {
  std::ofstream out(file);
  out.precision(17);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Sphere& s : data.spheres) {
    lo = lo.cwiseMin(s.position - Vec3::Constant(s.radius));
    hi = hi.cwiseMax(s.position + Vec3::Constant(s.radius));
  }
  out << title << "\n\n"
      << data.spheres.size() << " atoms\n"
      << data.bonds.size() << " bonds\n1 atom types\n1 bond types\n\n";
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    out << lo[a] - margin_m << ' ' << hi[a] + margin_m << ' ' << axes[a] << "lo " << axes[a]
        << "hi\n";
  out << "\nAtoms # bpm/sphere\n\n";
  for (std::size_t k = 0; k < data.spheres.size(); ++k) {
    const Sphere& s = data.spheres[k];
    out << data.ids[k] << " 1 1 " << 2.0 * s.radius << ' ' << densities[k] << ' ' << s.position.x()
        << ' ' << s.position.y() << ' ' << s.position.z() << '\n';
  }
  if (!data.bonds.empty()) {
    out << "\nBonds\n\n";
    for (std::size_t b = 0; b < data.bonds.size(); ++b)
      out << b + 1 << " 1 " << data.bonds[b].first << ' ' << data.bonds[b].second << '\n';
  }
  out.flush();
  if (!out) throw IoError(file.string());
}

}  // namespace pelletdem
