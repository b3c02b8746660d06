// SPDX-License-Identifier: MIT
#include "pelletdem/vtk_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "pelletdem/error.hpp"
#include "pelletdem/vtp_file.hpp"

namespace pelletdem {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The value of attribute `key` inside one XML tag, or empty.
std::string attribute(const std::string& tag, const std::string& key) {
  const std::string pattern = " " + key + "=\"";
  const std::size_t at = tag.find(pattern);
  if (at == std::string::npos) return {};
  const std::size_t begin = at + pattern.size(), end = tag.find('"', begin);
  return end == std::string::npos ? std::string() : tag.substr(begin, end - begin);
}

}  // namespace

std::vector<VtkSeriesEntry> read_pvd(const fs::path& pvd) {
  const std::string text = read_text(pvd);
  if (text.find("<VTKFile type=\"Collection\"") == std::string::npos)
    throw InputError(pvd.string(), "is not a VTK collection (.pvd) file");
  std::vector<VtkSeriesEntry> entries;
  for (std::size_t at = text.find("<DataSet"); at != std::string::npos;
       at = text.find("<DataSet", at + 1)) {
    const std::size_t end = text.find('>', at);
    if (end == std::string::npos) throw InputError(pvd.string(), "has an unterminated DataSet");
    const std::string tag = text.substr(at, end - at);
    const std::string time = attribute(tag, "timestep"), file = attribute(tag, "file");
    char* stop = nullptr;
    const double t = std::strtod(time.c_str(), &stop);
    if (time.empty() || *stop != '\0' || !std::isfinite(t) || file.empty() ||
        file.find('/') != std::string::npos)
      throw InputError(pvd.string(), "has a DataSet without a time or a plain file name");
    entries.push_back({t, pvd.parent_path() / file});
  }
  if (entries.empty()) throw InputError(pvd.string(), "lists no frames");
  return entries;
}

std::vector<double> vtk_data_array(const std::string& text, const std::string& name,
                                   std::size_t components, const fs::path& file) {
  const std::string key = "Name=\"" + name + "\"";
  std::size_t at = text.find(key);
  if (at == std::string::npos) throw InputError(file.string(), "has no DataArray '" + name + "'");
  const std::size_t open = text.rfind("<DataArray", at), begin = text.find('>', at);
  if (open == std::string::npos || begin == std::string::npos)
    throw InputError(file.string(), "has a malformed DataArray '" + name + "'");
  const std::string tag = text.substr(open, begin - open);
  const std::string declared = attribute(tag, "NumberOfComponents");
  if (std::to_string(components) != (declared.empty() ? "1" : declared))
    throw InputError(file.string(), "DataArray '" + name + "' has " +
                                        (declared.empty() ? "1" : declared) +
                                        " components, expected " + std::to_string(components));
  const std::string format = attribute(tag, "format");
  if (format == "appended" || format == "binary") {
    // A UInt64 byte count, then the values (vtp_file.hpp): raw after the AppendedData's '_',
    // or base64 inline.
    std::string block;
    if (format == "appended") {
      const std::size_t data = text.find("<AppendedData encoding=\"raw\">");
      const std::size_t underscore = data == std::string::npos ? data : text.find('_', data);
      char* stop = nullptr;
      const std::string offset_text = attribute(tag, "offset");
      const unsigned long long offset = std::strtoull(offset_text.c_str(), &stop, 10);
      if (underscore == std::string::npos || offset_text.empty() || *stop != '\0' ||
          offset > text.size() - underscore - 1)
        throw InputError(file.string(), "DataArray '" + name + "' has no appended data");
      block = text.substr(underscore + 1 + offset);
    } else {
      const std::size_t close = text.find("</DataArray>", begin);
      if (close == std::string::npos ||
          !base64_decode(text.substr(begin + 1, close - begin - 1), block))
        throw InputError(file.string(), "DataArray '" + name + "' is not base64");
    }
    std::uint64_t bytes = 0;
    if (block.size() < sizeof bytes)
      throw InputError(file.string(), "DataArray '" + name + "' is truncated");
    std::memcpy(&bytes, block.data(), sizeof bytes);
    const std::string type = attribute(tag, "type");
    const std::size_t width = type == "Float64" || type == "Int64" ? 8
                              : type == "Int32"                    ? 4
                              : type == "UInt8"                    ? 1
                                                                   : 0;
    if (width == 0) throw InputError(file.string(), "DataArray '" + name + "' has type " + type);
    if (bytes > block.size() - sizeof bytes || bytes % (width * components) != 0)
      throw InputError(file.string(), "DataArray '" + name + "' is truncated");
    std::vector<double> values(bytes / width);
    const char* at_value = block.data() + sizeof bytes;
    for (std::size_t k = 0; k < values.size(); ++k, at_value += width) {
      if (type == "Float64") {
        double v;
        std::memcpy(&v, at_value, 8);
        if (!std::isfinite(v))
          throw InputError(file.string(), "DataArray '" + name +
                                              "' holds a value that is not a "
                                              "finite number");
        values[k] = v;
      } else if (type == "Int64") {
        std::int64_t v;
        std::memcpy(&v, at_value, 8);
        values[k] = static_cast<double>(v);
      } else if (type == "Int32") {
        std::int32_t v;
        std::memcpy(&v, at_value, 4);
        values[k] = v;
      } else {
        values[k] = static_cast<unsigned char>(*at_value);
      }
    }
    return values;
  }
  const std::size_t close = text.find("</DataArray>", at);
  if (close == std::string::npos || close < begin)
    throw InputError(file.string(), "has a malformed DataArray '" + name + "'");
  if (format != "ascii")
    throw InputError(file.string(), "DataArray '" + name + "' is not ascii, binary or appended");
  std::vector<double> values;
  const char* p = text.c_str() + begin + 1;
  const char* const end = text.c_str() + close;
  while (p < end) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p >= end) break;
    char* stop = nullptr;
    errno = 0;
    const double v = std::strtod(p, &stop);
    if (stop == p || stop > end || errno == ERANGE || !std::isfinite(v))
      throw InputError(file.string(), "DataArray '" + name +
                                          "' holds a value that is not a "
                                          "finite number");
    values.push_back(v);
    p = stop;
  }
  if (values.size() % components != 0)
    throw InputError(file.string(), "DataArray '" + name + "' ends inside a tuple");
  return values;
}

FragmentInput read_fragment_frame(const fs::path& particles_vtp, const fs::path& bonds_vtp,
                                  const fs::path& broken_vtp) {
  FragmentInput in;
  const std::string text = read_text(particles_vtp);
  const std::vector<double> x = vtk_data_array(text, "position", 3, particles_vtp);
  const std::vector<double> r = vtk_data_array(text, "radius", 1, particles_vtp);
  const std::vector<double> m = vtk_data_array(text, "mass", 1, particles_vtp);
  const std::size_t n = r.size();
  if (x.size() != 3 * n || m.size() != n)
    throw InputError(particles_vtp.string(),
                     "its position, radius and mass arrays differ in length");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(r[i] > 0.0) || !(m[i] > 0.0))
      throw InputError(particles_vtp.string(),
                       "sphere " + std::to_string(i) + " has a radius or mass that is not > 0");
    in.position.emplace_back(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  }
  in.radius = r;
  in.mass = m;
  if (bonds_vtp.empty()) return in;
  const std::string bonds = read_text(bonds_vtp);
  const std::vector<double> ends = vtk_data_array(bonds, "connectivity", 1, bonds_vtp);
  const std::vector<double> state = vtk_data_array(bonds, "state", 1, bonds_vtp);
  if (ends.size() != 2 * state.size())
    throw InputError(bonds_vtp.string(), "has not two ends per bond state");
  for (std::size_t b = 0; b < state.size(); ++b) {
    for (double e : {ends[2 * b], ends[2 * b + 1]}) {
      if (e < 0.0 || e >= static_cast<double>(n) || e != std::floor(e))
        throw InputError(bonds_vtp.string(), "bond " + std::to_string(b) +
                                                 " has an end that is not a sphere of " +
                                                 particles_vtp.filename().string());
    }
    if (state[b] != 0.0 && state[b] != 1.0 && state[b] != 2.0)
      throw InputError(bonds_vtp.string(),
                       "bond " + std::to_string(b) + " has a state not 0, 1 or 2");
    in.first.push_back(static_cast<Index>(ends[2 * b]));
    in.second.push_back(static_cast<Index>(ends[2 * b + 1]));
    // 2: removed whole with debris, which stays one piece.
    in.intact.push_back(state[b] != 0.0 ? 1 : 0);
  }
  if (!broken_vtp.empty()) {
    const std::string broken = read_text(broken_vtp);
    in.bonds_initial = state.size() + vtk_data_array(broken, "break_time_s", 1, broken_vtp).size();
  }
  return in;
}

}  // namespace pelletdem
