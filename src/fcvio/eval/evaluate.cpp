// All trajectory metrics of one pair (see evaluate.hpp).

#include "fcvio/eval/evaluate.hpp"

#include <string>

#include "fcvio/core/error.hpp"

namespace fcvio::eval {

std::vector<Pose> applySimilarity(const Similarity& S, const std::vector<Pose>& traj) {
  std::vector<Pose> out;
  out.reserve(traj.size());
  for (const Pose& T : traj) out.push_back({(S.q * T.q).normalized(), S.apply(T.p)});
  return out;
}

TrajectoryEvaluation evaluateTrajectory(const std::vector<Pose>& est, const std::vector<Pose>& gt,
                                        const EvaluationOptions& options) {
  if (est.size() != gt.size()) {
    throw Error("evaluateTrajectory: estimate has " + std::to_string(est.size()) + " poses, ground truth " +
                std::to_string(gt.size()) + " (must be equal)");
  }
  if (est.size() < 2) { throw Error("evaluateTrajectory: needs at least 2 poses, got " + std::to_string(est.size())); }
  if (options.rpe_delta < 1) throw Error("evaluateTrajectory: rpe_delta must be >= 1");
  TrajectoryEvaluation r;
  r.poses = static_cast<int>(est.size());
  r.path_length_m = pathLength(gt);
  r.alignment = options.alignment;
  r.ate = absoluteTrajectoryError(est, gt, options.alignment);
  const std::vector<Pose> aligned = applySimilarity(r.ate.alignment, est);
  if (static_cast<std::size_t>(options.rpe_delta) < est.size()) {
    r.rpe = relativePoseError(aligned, gt, options.rpe_delta);
  } else {
    r.rpe.delta = options.rpe_delta;
  }
  r.devkit = kittiOdometryError(aligned, gt, options.devkit);
  r.paper = kittiOdometryError(aligned, gt, options.paper);
  return r;
}

TrajectoryEvaluation evaluateTrajectory(const MatchedTrajectories& matched, const EvaluationOptions& options) {
  if (matched.est.size() < 2) {
    throw Error("evaluateTrajectory: only " + std::to_string(matched.est.size()) + " poses matched by time (of " +
                std::to_string(matched.est_total) + " estimated, " + std::to_string(matched.gt_total) +
                " ground truth)");
  }
  return evaluateTrajectory(matched.est, matched.gt, options);
}

TrajectoryEvaluation evaluateTrajectory(const std::vector<Eigen::Matrix4d>& est, const std::vector<Eigen::Matrix4d>& gt,
                                        const EvaluationOptions& options) {
  std::vector<Pose> est_poses, gt_poses;
  for (const Eigen::Matrix4d& m : est) est_poses.push_back(Pose::fromMatrix(m));
  for (const Eigen::Matrix4d& m : gt) gt_poses.push_back(Pose::fromMatrix(m));
  TrajectoryEvaluation r = evaluateTrajectory(est_poses, gt_poses, options);
  // The relative protocols again on the raw matrices, aligned like the poses.
  const Similarity& S = r.ate.alignment;
  const Eigen::Matrix3d R = S.q.toRotationMatrix();
  std::vector<Eigen::Matrix4d> aligned = est;
  for (Eigen::Matrix4d& m : aligned) {
    m.topLeftCorner<3, 3>() = (R * m.topLeftCorner<3, 3>()).eval();
    m.topRightCorner<3, 1>() = (S.scale * (R * m.topRightCorner<3, 1>()) + S.p).eval();
  }
  r.devkit = kittiOdometryError(aligned, gt, options.devkit);
  r.paper = kittiOdometryError(aligned, gt, options.paper);
  return r;
}

const char* alignmentName(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone: return "none";
    case Alignment::kSE3: return "se3";
    case Alignment::kSim3: return "sim3";
  }
  return "?";
}

Alignment parseAlignment(const std::string& name) {
  if (name == "none") return Alignment::kNone;
  if (name == "se3") return Alignment::kSE3;
  if (name == "sim3") return Alignment::kSim3;
  throw Error("unknown alignment '" + name + "' (expected se3, sim3 or none)");
}

}  // namespace fcvio::eval
