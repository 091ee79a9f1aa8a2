#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <string>

namespace fcvio::app {
namespace {

std::string formatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const long total = std::lround(s);
  char buf[32];
  if (total >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", total / 60, total % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", total);
  }
  return buf;
}

}  // namespace

ProgressPrinter ProgressPrinter::forStderr() { return ProgressPrinter(stderr, isatty(2) != 0); }

void ProgressPrinter::operator()(const runner::Progress& p) {
  if (p.frames_total <= 0) return;
  const double frac = static_cast<double>(p.frames_done) / p.frames_total;
  const double eta = frac > 0 ? p.elapsed_s * (1.0 - frac) / frac : -1.0;
  const bool done = p.frames_done >= p.frames_total;
  if (tty_) {
    // Redraw at most ~20 times a second, and always the last frame.
    if (!done && last_print_s_ >= 0 && p.elapsed_s - last_print_s_ < 0.05) return;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    const std::string label = label_.empty() ? "" : label_ + "  ";
    std::fprintf(stream_, "\r%s[%s] %d/%d frames  %3d%%  ETA %-8s", label.c_str(), bar.c_str(), p.frames_done,
                 p.frames_total, static_cast<int>(100.0 * frac), formatDuration(eta).c_str());
    std::fflush(stream_);
    bar_open_ = true;
    last_print_s_ = p.elapsed_s;
    if (done) finish();
    return;
  }
  if (last_print_s_ < 0) last_print_s_ = 0;  // first line after ~5 s
  if (!done && p.elapsed_s - last_print_s_ < 5.0) return;
  const std::string label = label_.empty() ? "" : label_ + ", ";
  std::fprintf(stream_, "fcvio: %sframe %d/%d (%d%%), elapsed %s, ETA %s\n", label.c_str(), p.frames_done,
               p.frames_total, static_cast<int>(100.0 * frac), formatDuration(p.elapsed_s).c_str(),
               formatDuration(eta).c_str());
  std::fflush(stream_);
  last_print_s_ = p.elapsed_s;
}

void ProgressPrinter::finish() {
  if (!bar_open_) return;
  std::fputc('\n', stream_);
  std::fflush(stream_);
  bar_open_ = false;
}

}  // namespace fcvio::app
