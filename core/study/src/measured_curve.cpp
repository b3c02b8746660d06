// SPDX-License-Identifier: MIT
#include "pelletdem/measured_curve.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "pelletdem/error.hpp"
#include "pelletdem/types.hpp"

namespace pelletdem {

std::vector<CurvePoint> read_measured_curve(const std::filesystem::path& file,
                                            const SpecimenGeometry& g) {
  const std::string name = file.filename().string();
  std::ifstream in(file);
  if (!in) throw InputError(name, "cannot open file");
  std::string line;
  std::size_t line_no = 0;
  int col_d = -1, col_f = -1;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    int c = 0;
    while (std::getline(ss, cell, ',')) {
      while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
      if ((cell == "displacement_m" && col_d >= 0) || (cell == "force_N" && col_f >= 0))
        throw InputError(name,
                         "line " + std::to_string(line_no) + ": duplicate column '" + cell + "'");
      if (cell == "displacement_m") col_d = c;
      if (cell == "force_N") col_f = c;
      ++c;
    }
    columns = static_cast<std::size_t>(c);
    break;
  }
  if (col_d < 0 || col_f < 0)
    throw InputError(
        name, "line " + std::to_string(line_no) + ": header must name displacement_m and force_N");
  const double r = 0.5 * g.diameter;
  const double reference = g.diametrical ? g.diameter : g.length;
  std::vector<CurvePoint> curve;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != columns)
      throw InputError(name, "line " + std::to_string(line_no) + ": expected " +
                                 std::to_string(columns) + " columns");
    double d = 0.0, f = 0.0;
    const auto parse = [&](const std::string& s, double& v, const char* what) {
      std::string t = s;
      while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.pop_back();
      auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v)) {
        throw InputError(
            name, "line " + std::to_string(line_no) + ": bad number '" + t + "' in column " + what);
      }
    };
    parse(cells[static_cast<std::size_t>(col_d)], d, "displacement_m");
    parse(cells[static_cast<std::size_t>(col_f)], f, "force_N");
    const double stress = g.diametrical ? f / (r * g.length) : f / (kPi * r * r);
    curve.push_back({d / reference, stress});
  }
  if (curve.empty()) throw InputError(name, "no data rows");
  // Curves the analysis cannot read honestly are refused, never turned into a modulus of 0 or
  // a negative strain.
  constexpr std::size_t kMinimumPoints = 10;
  if (curve.size() < kMinimumPoints)
    throw InputError(name, std::to_string(curve.size()) +
                               " data rows; the analysis needs at least " +
                               std::to_string(kMinimumPoints));
  for (std::size_t k = 1; k < curve.size(); ++k) {
    if (curve[k].strain < curve[k - 1].strain)
      throw InputError(name, "displacement_m decreases at data row " + std::to_string(k + 1) +
                                 " (the closing must not reverse)");
  }
  bool any_force = false;
  for (const auto& c : curve) any_force = any_force || c.stress > 0.0;
  if (!any_force) throw InputError(name, "force_N is never positive (no compression recorded)");
  if (curve.front().strain < 0.0) throw InputError(name, "displacement_m starts below 0");
  return curve;
}

}  // namespace pelletdem
