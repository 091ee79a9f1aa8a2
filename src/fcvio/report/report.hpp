#pragma once
// `fcvio report DIR`: figures (PNG and SVG, DIR/figures/) and one
// self-contained DIR/report.html (relative links only; no scripts, fonts or
// network). DIR is one of
//   - a run directory (frames.csv; `fcvio run|demo --out DIR`),
//   - a directory whose subdirectories are run directories of the same
//     recording, e.g. one per method: their trajectories and curves are
//     overlaid, labelled by metrics.json "method" (else the folder name),
//   - a bench directory (results.csv; `fcvio bench --out DIR`): the Table I
//     layout, per-drive bars and the Monte Carlo spread; run subdirectories,
//     if any, are added as above.

#include <string>
#include <vector>

namespace fcvio::report {

struct ReportOptions {
  std::string dir;
  /// Frames (0-based rows of frames.csv) for confidence figures; empty: the
  /// automatic choice (report::chooseConfidenceFrames).
  std::vector<int> confidence_frames;
  int auto_confidence_frames = 3;
};

struct ReportFigure {
  std::string section, title, caption;
  std::string png, svg;  ///< relative to the report directory
  int width = 0, height = 0;
};

struct ReportResult {
  std::string html_path;
  std::vector<ReportFigure> figures;
  std::vector<std::string> notes;  ///< what could not be drawn, and why
};

/// Writes the report. Throws fcvio::Error naming the file for a directory that
/// is none of the above or holds a missing / malformed file.
ReportResult writeReport(const ReportOptions& options);

/// "3,17,40" -> {3, 17, 40}; throws fcvio::Error on anything else.
std::vector<int> parseFrameList(const std::string& list);

}  // namespace fcvio::report
