#pragma once
// Progress display of the app (stderr): on a terminal a one-line bar with the
// frame count and the ETA, redrawn in place; otherwise one line about every
// 5 s, so logs stay short. A label ("run 2/5") prefixes both when several
// runs share the display.

#include <chrono>
#include <cstdio>
#include <string>
#include <utility>

#include "fcvio/runner/run.hpp"

namespace fcvio::app {

class ProgressPrinter {
 public:
  /// `stream` is written to; `tty` selects the bar (else periodic lines).
  ProgressPrinter(std::FILE* stream, bool tty) : stream_(stream), tty_(tty) {}
  /// Detects whether stderr is a terminal.
  static ProgressPrinter forStderr();

  /// Shown before the frame count, e.g. "run 2/5"; "" for none.
  void setLabel(std::string label) { label_ = std::move(label); }

  void operator()(const runner::Progress& p);
  /// Ends the bar's line (no-op when nothing is pending).
  void finish();

 private:
  std::FILE* stream_;
  bool tty_;
  bool bar_open_ = false;
  double last_print_s_ = -1.0;
  std::string label_;
};

}  // namespace fcvio::app
