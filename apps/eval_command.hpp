#pragma once
// `fcvio eval`: every trajectory metric of an estimate against a ground truth
// read from KITTI or TUM files, printed as a table and optionally written as
// JSON. Errors throw fcvio::Error (main prints "fcvio: error: ...", exit 1).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fcvio/eval/evaluate.hpp"

namespace fcvio::app {

struct EvalArgs {
  std::string gt_path;
  std::string est_path;
  std::string format;  ///< "kitti", "tum" or "" (inferred)
  std::string align = "se3";
  std::string json_path;   ///< "" for none
  double max_dt_s = 0.01;  ///< TUM association limit
  int rpe_delta = 1;       ///< RPE frame delta
};

enum class TrajectoryFormat { kKitti, kTum };

/// From the field count of the first pose line (blank and '#' lines skipped):
/// 12 -> KITTI, 8 -> TUM. Throws naming `source` and the line otherwise.
TrajectoryFormat inferTrajectoryFormat(const std::string& text, const std::string& source);

/// The 4x4 matrices of KITTI text as written (validated with
/// io::parseKittiPoses first, so errors name the file and line).
std::vector<Eigen::Matrix4d> parseKittiMatrices(const std::string& text, const std::string& source);

/// What `fcvio eval` computed.
struct EvalReport {
  TrajectoryFormat format = TrajectoryFormat::kKitti;
  std::size_t est_poses = 0, gt_poses = 0;  ///< in the files
  double max_abs_dt_s = 0;                  ///< TUM: largest association time difference
  eval::TrajectoryEvaluation metrics;
};

EvalReport evaluateFiles(const EvalArgs& args);
std::string formatEvalTable(const EvalArgs& args, const EvalReport& report);
std::string formatEvalJson(const EvalArgs& args, const EvalReport& report);

/// The whole command: evaluate, print the table to stdout, write --json.
int runEval(const EvalArgs& args);

}  // namespace fcvio::app
