// SPDX-License-Identifier: MIT
#pragma once
/// One VTK XML PolyData (.vtp) file written array by array in one of three encodings
/// (`/output/vtk_format`): "ascii" (readable, %.17g), "binary" (appended raw data: each array a
/// UInt64 byte count and its little-endian values after `<AppendedData encoding="raw">_`,
/// the smallest and fastest), or "base64" (each array inline, its UInt64 byte count and values
/// base64-encoded together, for tools that cannot read raw bytes in XML). ParaView and VTK read
/// all three; vtk_reader.hpp reads them back.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pelletdem/types.hpp"

namespace pelletdem {

enum class VtkEncoding { ascii, binary, base64 };

/// "ascii", "binary", "base64" (the schema's enum); anything else is ascii.
VtkEncoding vtk_encoding_from_name(const std::string& name);

class VtpFile {
 public:
  VtpFile(const std::filesystem::path& file, VtkEncoding encoding);
  /// The piece's counts; call once, first.
  void begin_piece(std::size_t points, std::size_t verts, std::size_t lines, std::size_t polys);
  /// `<Points>`, `<PointData …>`, `<CellData …>`, `<Verts>`, `<Lines>`, `<Polys>`: opened with
  /// their attributes (e.g. `Scalars="radius"`), closed by name.
  void open(const std::string& section, const std::string& attributes = "");
  void close(const std::string& section);
  /// The `<Points>` section: the points' coordinates.
  void points(const std::vector<Vec3>& positions);
  void array(const std::string& name, const std::vector<double>& v);
  void array(const std::string& name, const std::vector<Vec3>& v);
  /// Four components in the order w, x, y, z.
  void array(const std::string& name, const std::vector<Quaternion>& v);
  /// Integer arrays: `type` is Int64, Int32 or UInt8 (values are written in that width).
  void array(const std::string& name, const std::vector<std::int64_t>& v,
             const char* type = "Int64");
  /// Ends the piece and the file (the appended data last); throws IoError on a failed write.
  void finish();

 private:
  /// A Float64 array of `components` values per tuple, `flat` holding them tuple by tuple.
  void float_array(const std::string& name, int components, const std::vector<double>& flat);
  void raw_array(const std::string& name, const char* type, int components, const void* data,
                 std::size_t bytes);
  std::filesystem::path file_;
  VtkEncoding encoding_;
  std::ofstream out_;
  std::string appended_;  ///< binary: the blocks after the XML
};

/// Base64 (RFC 4648, with padding) of `bytes`.
std::string base64_encode(const std::string& bytes);
/// The bytes of base64 text (whitespace skipped); false if it is not base64.
bool base64_decode(const std::string& text, std::string& bytes);

}  // namespace pelletdem
