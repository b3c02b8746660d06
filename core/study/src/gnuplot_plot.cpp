// SPDX-License-Identifier: MIT
#include "pelletdem/gnuplot_plot.hpp"

#include "pelletdem/safe_text.hpp"

namespace pelletdem {

GnuplotPlot::GnuplotPlot(const std::filesystem::path& png, const std::string& title,
                         const std::filesystem::path& data)
    : png_path_(png) {
  std::string png_literal, title_literal;
  if (!gnuplot_file_literal(png, png_literal) || !gnuplot_single_quoted(title, title_literal) ||
      !gnuplot_file_literal(data, data_))
    return;
  pipe_ = popen("gnuplot 2>/dev/null", "w");
  if (pipe_ == nullptr) return;
  std::fprintf(pipe_,
               "set terminal pngcairo size 900,600 noenhanced\n"
               "set output %s\nset datafile separator ','\nset title %s\n",
               png_literal.c_str(), title_literal.c_str());
}

GnuplotPlot::~GnuplotPlot() {
  if (pipe_ != nullptr) pclose(pipe_);
}

bool GnuplotPlot::finish() {
  if (pipe_ == nullptr) return false;
  const int rc = pclose(pipe_);
  pipe_ = nullptr;
  std::error_code ec;
  return rc == 0 && std::filesystem::exists(png_path_, ec);
}

}  // namespace pelletdem
