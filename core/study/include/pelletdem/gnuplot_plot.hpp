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
  GnuplotPlot(const std::filesystem::path& png, const std::string& title,
              const std::filesystem::path& data);
  ~GnuplotPlot();
  GnuplotPlot(const GnuplotPlot&) = delete;
  GnuplotPlot& operator=(const GnuplotPlot&) = delete;

  /// False: no plot will be made (write nothing, finish() returns false).
  bool ok() const { return pipe_ != nullptr; }
  /// The script's input; the terminal, output, CSV separator and title are already set.
  std::FILE* script() const { return pipe_; }
  /// The data file as a gnuplot string literal, for the plot command.
  const std::string& data() const { return data_; }
  /// Ends the script: true if gnuplot succeeded and the PNG exists.
  bool finish();

 private:
  std::filesystem::path png_path_;
  std::string data_;
  std::FILE* pipe_ = nullptr;
};

}  // namespace pelletdem
