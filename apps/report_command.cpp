// `fcvio report`.

#include "report_command.hpp"

#include <chrono>
#include <cstdio>

#include "fcvio/core/error.hpp"
#if FCVIO_WITH_REPORT
#include "fcvio/report/report.hpp"
#endif

namespace fcvio::app {

CLI::App* registerReportCommand(CLI::App& app, ReportArgs& args) {
  CLI::App* r = app.add_subcommand("report",
                                   "Write figures (PNG and SVG, DIR/figures/) and a self-contained DIR/report.html for "
                                   "a run directory, a directory of run directories (methods overlaid) or a bench "
                                   "directory");
  r->add_option("dir", args.dir, "Run, multi-run or bench directory")->required();
  r->add_option("--confidence-frames", args.confidence_frames,
                "Comma-separated frames (0-based rows of frames.csv) to draw confidence fields for; "
                "default: the most forward, the most turning and a median frame");
  r->add_flag("--quiet,-q", args.quiet, "Print nothing on success");
  return r;
}

#if FCVIO_WITH_REPORT

int reportCommand(const ReportArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  report::ReportOptions options;
  options.dir = args.dir;
  options.confidence_frames = report::parseFrameList(args.confidence_frames);
  const report::ReportResult r = report::writeReport(options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!args.quiet) {
    std::printf("fcvio report: %zu figures, %s (%.1f s)\n", r.figures.size(), r.html_path.c_str(), seconds);
    std::fflush(stdout);
  }
  return 0;
}

void autoReport(const std::string& dir, bool no_report) {
  if (no_report) return;
  ReportArgs report;
  report.dir = dir;
  reportCommand(report);
}

#else  // built with FCVIO_BUILD_REPORT=OFF: the command stays, so that scripts get a clear error

namespace {
constexpr const char* kNoReport =
    "this fcvio was built without the report module (FCVIO_BUILD_REPORT=OFF): no figures or report.html";
}

int reportCommand(const ReportArgs& /*args*/) { throw Error(std::string("report: ") + kNoReport); }

// On stdout, where a report's "fcvio report: N figures" line would be.
void autoReport(const std::string& /*dir*/, bool no_report) {
  if (no_report) return;
  std::printf("fcvio report: none, %s\n", kNoReport);
  std::fflush(stdout);
}

#endif

void addNoReportFlag(CLI::App* cmd, bool& no_report) {
  cmd->add_flag("--no-report", no_report, "Do not write figures and report.html at the end (see `fcvio report`)");
}

}  // namespace fcvio::app
