// SPDX-License-Identifier: MIT
#pragma once
/// How a run shows its progress: on a terminal, one bar redrawn in place on stdout (where the log
/// goes); otherwise (a pipe, a batch log, `--log-format json`) a log line each time (README
/// "Progress").
#include <string>

namespace pelletdem {

class ProgressDisplay {
 public:
  /// `bar`: redraw one line in place (stdout is a terminal and the log is text).
  explicit ProgressDisplay(bool bar) : bar_(bar) {}
  ~ProgressDisplay() { finish(); }
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;

  /// `fraction` of the bar filled (0–1; < 0: no bar, the text alone), `text` beside it.
  void update(double fraction, const std::string& text);
  /// Before another log line: the bar's line is cleared (it comes back at the next update).
  void clear();
  /// Ends the bar's line (the run is over).
  void finish();

 private:
  bool bar_;
  bool drawn_ = false;
};

/// The bar itself: `width` cells, '#' filled to `fraction` (clamped to 0–1), '-' after.
std::string progress_bar(double fraction, int width);

}  // namespace pelletdem
