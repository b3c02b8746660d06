// SPDX-License-Identifier: MIT
#include "pelletdem/gnuplot_plot.hpp"

#include <cstdlib>
#include <fstream>

#include "pelletdem/safe_text.hpp"

namespace pelletdem {

GnuplotPlot::GnuplotPlot(const std::filesystem::path& png, const std::string& title,
                         const std::filesystem::path& data, const std::filesystem::path& svg,
                         const std::filesystem::path& script_file)
    : png_path_(png), svg_path_(svg), script_path_(script_file) {
  std::string png_literal, title_literal;
  if (!gnuplot_file_literal(png, png_literal) || !gnuplot_single_quoted(title, title_literal) ||
      !gnuplot_file_literal(data, data_) ||
      (!svg.empty() && !gnuplot_file_literal(svg, svg_literal_)))
    return;
  // The script is collected in memory, then saved (when asked) and piped to gnuplot whole.
  script_ = open_memstream(&text_, &text_size_);
  if (script_ == nullptr) return;
  std::fprintf(script_,
               "set terminal pngcairo size 900,600 noenhanced\n"
               "set output %s\nset datafile separator ','\nset title %s\n",
               png_literal.c_str(), title_literal.c_str());
}

GnuplotPlot::~GnuplotPlot() {
  if (script_ != nullptr) std::fclose(script_);
  std::free(text_);
}

bool GnuplotPlot::finish() {
  if (script_ == nullptr) return false;
  if (!svg_path_.empty()) {
    // The PNG is complete when its output is closed; the same plot again, as SVG.
    std::fprintf(script_,
                 "set output\nset terminal svg size 900,600 noenhanced dynamic font 'Sans,12'\n"
                 "set output %s\nreplot\nset output\n",
                 svg_literal_.c_str());
  }
  std::fclose(script_);
  script_ = nullptr;
  if (text_ == nullptr) return false;
  if (!script_path_.empty()) {
    std::ofstream gp(script_path_);
    gp.write(text_, static_cast<std::streamsize>(text_size_));
  }
  std::FILE* pipe = popen("gnuplot 2>/dev/null", "w");
  if (pipe == nullptr) return false;
  const bool sent = std::fwrite(text_, 1, text_size_, pipe) == text_size_;
  const int rc = pclose(pipe);
  std::error_code ec;
  return sent && rc == 0 && std::filesystem::exists(png_path_, ec) &&
         (svg_path_.empty() || std::filesystem::exists(svg_path_, ec));
}

}  // namespace pelletdem
