// SPDX-License-Identifier: MIT
#include "pelletdem/progress_display.hpp"

#include <spdlog/spdlog.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pelletdem {
namespace {

/// Columns of the terminal on stdout (80 when it does not say): a line longer than this would
/// wrap, and the carriage return would redraw only its last part.
std::size_t terminal_columns() {
  winsize size{};
  if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 80;
}

}  // namespace

std::string progress_bar(double fraction, int width) {
  const double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(std::floor(f * width + 1e-9));
  std::string bar(static_cast<std::size_t>(width) + 2, '-');
  bar.front() = '[';
  bar.back() = ']';
  for (int k = 0; k < filled; ++k) bar[static_cast<std::size_t>(k) + 1] = '#';
  return bar;
}

void ProgressDisplay::update(double fraction, const std::string& text) {
  if (!bar_) {
    spdlog::info("{}", text);
    return;
  }
  std::string line = fraction >= 0.0 ? progress_bar(fraction, 24) + " " + text : text;
  const std::size_t columns = terminal_columns();
  if (line.size() >= columns) line.resize(columns - 1);  // ASCII: bytes are columns
  // \r: back to the start of the line; ESC[K: erase what a longer earlier line left.
  std::fprintf(stdout, "\r%s\x1b[K", line.c_str());
  std::fflush(stdout);
  drawn_ = true;
}

void ProgressDisplay::clear() {
  if (!drawn_) return;
  std::fprintf(stdout, "\r\x1b[K");
  std::fflush(stdout);
  drawn_ = false;
}

void ProgressDisplay::finish() {
  if (!drawn_) return;
  std::fputc('\n', stdout);
  std::fflush(stdout);
  drawn_ = false;
}

}  // namespace pelletdem
