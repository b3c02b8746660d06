// SPDX-License-Identifier: MIT
#include "pelletdem/vtp_file.hpp"

#include <cstring>

#include "pelletdem/error.hpp"

namespace pelletdem {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// `n` values of type From as little-endian To (x86-64: the host order).
template <class To, class From>
std::string packed(const std::vector<From>& v) {
  std::string bytes(v.size() * sizeof(To), '\0');
  for (std::size_t k = 0; k < v.size(); ++k) {
    const To x = static_cast<To>(v[k]);
    std::memcpy(bytes.data() + k * sizeof(To), &x, sizeof(To));
  }
  return bytes;
}

}  // namespace

VtkEncoding vtk_encoding_from_name(const std::string& name) {
  if (name == "binary") return VtkEncoding::binary;
  if (name == "base64") return VtkEncoding::base64;
  return VtkEncoding::ascii;
}

std::string base64_encode(const std::string& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t k = 0;
  for (; k + 2 < bytes.size(); k += 3) {
    const auto a = static_cast<unsigned char>(bytes[k]),
               b = static_cast<unsigned char>(bytes[k + 1]),
               c = static_cast<unsigned char>(bytes[k + 2]);
    out += kAlphabet[a >> 2];
    out += kAlphabet[((a & 3) << 4) | (b >> 4)];
    out += kAlphabet[((b & 15) << 2) | (c >> 6)];
    out += kAlphabet[c & 63];
  }
  if (k < bytes.size()) {
    const auto a = static_cast<unsigned char>(bytes[k]);
    const auto b = k + 1 < bytes.size() ? static_cast<unsigned char>(bytes[k + 1]) : 0;
    out += kAlphabet[a >> 2];
    out += kAlphabet[((a & 3) << 4) | (b >> 4)];
    out += k + 1 < bytes.size() ? kAlphabet[(b & 15) << 2] : '=';
    out += '=';
  }
  return out;
}

bool base64_decode(const std::string& text, std::string& bytes) {
  bytes.clear();
  unsigned value = 0;
  int bits = 0;
  bool padding = false;
  for (char ch : text) {
    if (ch == ' ' || ch == '\n' || ch == '\r' || ch == '\t') continue;
    if (ch == '=') {
      padding = true;
      continue;
    }
    const char* at = std::strchr(kAlphabet, ch);
    if (ch == '\0' || at == nullptr || padding) return false;
    value = (value << 6) | static_cast<unsigned>(at - kAlphabet);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes += static_cast<char>((value >> bits) & 0xFF);
    }
  }
  return true;
}

VtpFile::VtpFile(const std::filesystem::path& file, VtkEncoding encoding)
    : file_(file), encoding_(encoding), out_(file, std::ios::binary) {
  out_.precision(17);
}

void VtpFile::begin_piece(std::size_t points, std::size_t verts, std::size_t lines,
                          std::size_t polys) {
  out_ << "<?xml version=\"1.0\"?>\n"
       << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
          "header_type=\"UInt64\">\n"
       << "  <PolyData>\n"
       << "    <Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"" << verts
       << "\" NumberOfLines=\"" << lines << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << polys
       << "\">\n";
}

void VtpFile::open(const std::string& section, const std::string& attributes) {
  out_ << "      <" << section << (attributes.empty() ? "" : " ") << attributes << ">\n";
}

void VtpFile::close(const std::string& section) {
  out_ << "      </" << section << ">\n";
}

void VtpFile::points(const std::vector<Vec3>& positions) {
  open("Points");
  array("position", positions);
  close("Points");
}

void VtpFile::raw_array(const std::string& name, const char* type, int components, const void* data,
                        std::size_t bytes) {
  out_ << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\"";
  if (components != 1) out_ << " NumberOfComponents=\"" << components << "\"";
  std::string block(sizeof(std::uint64_t) + bytes, '\0');
  const std::uint64_t header = bytes;
  std::memcpy(block.data(), &header, sizeof header);
  if (bytes > 0) std::memcpy(block.data() + sizeof header, data, bytes);
  if (encoding_ == VtkEncoding::binary) {
    out_ << " format=\"appended\" offset=\"" << appended_.size() << "\"/>\n";
    appended_ += block;
  } else {
    out_ << " format=\"binary\">\n          " << base64_encode(block) << "\n        </DataArray>\n";
  }
}

void VtpFile::float_array(const std::string& name, int components,
                          const std::vector<double>& flat) {
  if (encoding_ != VtkEncoding::ascii) {
    raw_array(name, "Float64", components, flat.data(), flat.size() * sizeof(double));
    return;
  }
  out_ << "        <DataArray type=\"Float64\" Name=\"" << name << "\"";
  if (components != 1) out_ << " NumberOfComponents=\"" << components << "\"";
  out_ << " format=\"ascii\">\n";
  const auto width = static_cast<std::size_t>(components);
  for (std::size_t k = 0; k < flat.size(); k += width) {
    out_ << "          " << flat[k];
    for (std::size_t c = 1; c < width; ++c) out_ << ' ' << flat[k + c];
    out_ << '\n';
  }
  out_ << "        </DataArray>\n";
}

void VtpFile::array(const std::string& name, const std::vector<double>& v) {
  float_array(name, 1, v);
}

void VtpFile::array(const std::string& name, const std::vector<Vec3>& v) {
  std::vector<double> flat;
  flat.reserve(3 * v.size());
  for (const Vec3& x : v) flat.insert(flat.end(), {x.x(), x.y(), x.z()});
  float_array(name, 3, flat);
}

void VtpFile::array(const std::string& name, const std::vector<Quaternion>& v) {
  std::vector<double> flat;
  flat.reserve(4 * v.size());
  for (const Quaternion& q : v) flat.insert(flat.end(), {q.w, q.x, q.y, q.z});
  float_array(name, 4, flat);
}

void VtpFile::array(const std::string& name, const std::vector<std::int64_t>& v, const char* type) {
  if (encoding_ != VtkEncoding::ascii) {
    const std::string bytes = std::strcmp(type, "Int32") == 0   ? packed<std::int32_t>(v)
                              : std::strcmp(type, "UInt8") == 0 ? packed<std::uint8_t>(v)
                                                                : packed<std::int64_t>(v);
    raw_array(name, type, 1, bytes.data(), bytes.size());
    return;
  }
  out_ << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (std::int64_t x : v) out_ << "          " << x << '\n';
  out_ << "        </DataArray>\n";
}

void VtpFile::finish() {
  out_ << "    </Piece>\n  </PolyData>\n";
  if (encoding_ == VtkEncoding::binary) {
    out_ << "  <AppendedData encoding=\"raw\">\n   _";
    out_.write(appended_.data(), static_cast<std::streamsize>(appended_.size()));
    out_ << "\n  </AppendedData>\n";
  }
  out_ << "</VTKFile>\n";
  out_.flush();
  if (!out_) throw IoError(file_.string());
}

}  // namespace pelletdem
