#pragma once
// `fcvio report DIR` (report::writeReport), and the automatic report at the
// end of `fcvio demo`, `fcvio run` and `fcvio bench` (off with --no-report).

#include <CLI/CLI.hpp>
#include <string>

namespace fcvio::app {

struct ReportArgs {
  std::string dir;
  std::string confidence_frames;  ///< "3,17,40": frames for confidence figures ("" = automatic)
  bool quiet = false;
};

/// Adds the `report` subcommand with its options bound to `args`.
CLI::App* registerReportCommand(CLI::App& app, ReportArgs& args);

/// Writes the report; prints its path and figure count (unless quiet) on stdout.
/// Returns the exit status (0); errors throw fcvio::Error, as does an app
/// built without the report module.
int reportCommand(const ReportArgs& args);

/// The report at the end of demo / run / bench, unless no_report.
void autoReport(const std::string& dir, bool no_report);

/// Adds --no-report to a command that writes a report at its end.
void addNoReportFlag(CLI::App* cmd, bool& no_report);

}  // namespace fcvio::app
