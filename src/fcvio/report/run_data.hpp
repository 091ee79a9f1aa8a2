#pragma once
// Readers of what the report plots: the files of a run directory
// (runner/outputs.hpp) and of a bench directory (apps/bench.hpp). Every reader
// throws fcvio::Error naming the file (and line) on missing or malformed input.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fcvio/config/config.hpp"

namespace fcvio::report {

/// A CSV file with a header row (RFC 4180 quoting).
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  ///< file line of each row, for messages

  bool has(const std::string& column) const;
  /// The column as numbers: empty cells are NaN; throws fcvio::Error
  /// "path:line: column 'c': ..." on anything else that is not a number, and
  /// "path: missing column 'c'" when the header lacks it.
  std::vector<double> numbers(const std::string& column) const;
  std::vector<std::string> texts(const std::string& column) const;

 private:
  int index(const std::string& column) const;
};

/// Reads a CSV file; every row must have the header's field count.
CsvTable readCsv(const std::string& path);

/// features.csv (runner/outputs.hpp), parsed once: one entry per feature per frame.
struct FeatureTable {
  std::vector<int> frame;  ///< row of frames.csv
  std::vector<double> u_px, v_px, confidence;
  std::vector<std::string> status;  ///< inlier | rejected | unused
};

/// One run directory (`fcvio run|demo --out DIR`).
struct RunData {
  std::string dir;
  std::string label;                     ///< method (metrics.json) or the folder name
  CsvTable frames;                       ///< frames.csv (required)
  std::vector<Eigen::Matrix4d> est, gt;  ///< trajectory_kitti.txt, groundtruth_kitti.txt
  nlohmann::json metrics;                ///< metrics.json (empty object when missing)
  std::optional<config::Config> config;  ///< config.yaml when present
  std::optional<FeatureTable> features;  ///< features.csv when present
  /// images.txt when present: (t_s, image path) of every camera frame of the recording.
  std::vector<std::pair<double, std::string>> images;
  std::vector<std::string> notes;  ///< what was missing (shown in the report)
};

/// True when `dir` holds a frames.csv.
bool isRunDirectory(const std::string& dir);
/// Reads a run directory: frames.csv must exist and hold the columns t_s,
/// kind, features, inliers and rejected; the other files are optional (a note
/// says what is missing) but must be well-formed when present.
RunData readRunDirectory(const std::string& dir);

/// True when `dir` holds a bench's results.csv.
bool isBenchDirectory(const std::string& dir);

/// One ok row of a bench's results.csv.
struct BenchResult {
  std::string drive, method;
  int run = 0;
  double paper_trans_pct = 0, paper_rot_deg_per_m = 0;  ///< NaN when undefined
  double devkit_trans_pct = 0, devkit_rot_deg_per_m = 0;
  double ate_rmse_m = 0;
  int frames = 0;
};

struct BenchData {
  std::string dir;
  std::vector<BenchResult> results;  ///< status ok only
  int failed = 0;
  std::vector<std::string> drives, methods;  ///< in file order
  std::string table_md;                      ///< table.md ("" when missing)
  nlohmann::json summary;                    ///< summary.json (empty object when missing)
};

BenchData readBenchDirectory(const std::string& dir);

}  // namespace fcvio::report
