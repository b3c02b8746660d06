// SPDX-License-Identifier: MIT
#pragma once
/// One gnuplot process drawing one PNG from one CSV file: the output and data paths and the title
/// arrive as gnuplot string literals (quotes doubled, paths absolute: safe_text.hpp), so no name
/// can break the script. A missing gnuplot, or a text no literal can carry, means no plot.
#include <cstdio>
#include <filesystem>
#include <string>

namespace pelletdem {

class GnuplotPlot {
 public:
  /// `svg` (may be empty): the same figure also as SVG (for papers), drawn by finish();
  /// `script_file` (may be empty): the gnuplot script saved there, to edit and rerun.
  GnuplotPlot(const std::filesystem::path& png, const std::string& title,
              const std::filesystem::path& data, const std::filesystem::path& svg = {},
              const std::filesystem::path& script_file = {});
  ~GnuplotPlot();
  GnuplotPlot(const GnuplotPlot&) = delete;
  GnuplotPlot& operator=(const GnuplotPlot&) = delete;

  /// False: no plot will be made (write nothing, finish() returns false).
  bool ok() const { return script_ != nullptr; }
  /// The script's input; the terminal, output, CSV separator and title are already set.
  std::FILE* script() const { return script_; }
  /// The data file as a gnuplot string literal, for the plot command.
  const std::string& data() const { return data_; }
  /// Ends the script (replotting to the SVG when asked), saves it when asked, and runs gnuplot:
  /// true if gnuplot succeeded and the PNG (and the SVG) exist.
  bool finish();

 private:
  std::filesystem::path png_path_, svg_path_, script_path_;
  std::string data_, svg_literal_;
  std::FILE* script_ = nullptr;  ///< open_memstream over text_
  char* text_ = nullptr;
  std::size_t text_size_ = 0;
};

}  // namespace pelletdem
