#pragma once
// Trajectory error metrics. A library: pure functions returning structs, no
// I/O, no plotting. Inputs are equal-length trajectories of poses T_w_x (the
// pose of frame x in a world frame), index k of the estimate matched to index k
// of the ground truth. Every function throws fcvio::Error on unequal lengths,
// fewer than 2 poses, or an out-of-range argument.
//
// Rotation errors use the right (local) convention of the filter:
//   dth = Log(q_est^-1 q_gt), angle |dth| in [0, pi].

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "fcvio/core/types.hpp"

namespace fcvio::eval {

/// How the estimate is aligned to the ground truth before the ATE.
enum class Alignment {
  kNone,  ///< no alignment: both trajectories are in the same frame
  kSE3,   ///< rotation + translation (Umeyama without scale)
  kSim3,  ///< rotation + translation + scale (monocular-style evaluation)
};

/// The transform S that maps estimated positions into the ground-truth frame:
/// p_gt ~ scale * (q * p_est) + p.
struct Similarity {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return scale * (q * x) + p; }
};

/// Least-squares alignment of the estimated positions onto the ground truth
/// (Umeyama 1991 via Eigen::umeyama). kNone returns the identity.
Similarity alignPositions(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& gt,
                          Alignment alignment);

/// Absolute trajectory error of the positions.
struct AteResult {
  double rmse_m = 0;             ///< RMSE of |S p_est - p_gt| after the alignment
  double mean_m = 0;             ///< mean of the aligned errors
  double median_m = 0;           ///< median of the aligned errors
  double max_m = 0;              ///< largest aligned error
  double rmse_unaligned_m = 0;   ///< RMSE of |p_est - p_gt| with no alignment (meaningful when
                                 ///< both trajectories start at the same pose in the same frame)
  Similarity alignment;          ///< the transform applied (identity for kNone)
  std::vector<double> errors_m;  ///< aligned error per pose
};
AteResult absoluteTrajectoryError(const std::vector<Pose>& est, const std::vector<Pose>& gt,
                                  Alignment alignment = Alignment::kSE3);
/// Stamped trajectories: also throws when the timestamps of index k differ.
AteResult absoluteTrajectoryError(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                                  Alignment alignment = Alignment::kSE3);

/// The poses of a stamped trajectory (for the Pose-only functions below).
std::vector<Pose> toPoses(const std::vector<StampedPose>& traj);

/// Sum of |p_{k+1} - p_k| over the trajectory, m.
double pathLength(const std::vector<Pose>& traj);

/// End-point error and drift of the unaligned estimate.
struct DriftResult {
  double path_length_m = 0;           ///< ground-truth path length
  double end_error_m = 0;             ///< |p_est_end - p_gt_end|
  double final_drift_pct = 0;         ///< 100 * end_error_m / path_length_m; NaN when the path length is 0
  double rotation_error_end_deg = 0;  ///< |Log(q_est_end^-1 q_gt_end)|, deg
};
DriftResult finalDrift(const std::vector<Pose>& est, const std::vector<Pose>& gt);

/// Relative pose error over a fixed frame delta: for every i, the error of the
/// relative motion E_i = (T_gt_i^-1 T_gt_{i+d})^-1 (T_est_i^-1 T_est_{i+d}).
/// Independent of any global alignment.
struct RpeResult {
  int delta = 1;            ///< frame delta d
  int pairs = 0;            ///< number of (i, i+d) pairs
  double trans_rmse_m = 0;  ///< RMSE of |t(E_i)|
  double trans_mean_m = 0;
  double trans_max_m = 0;
  double rot_rmse_deg = 0;  ///< RMSE of the angle of E_i
  double rot_mean_deg = 0;
  double rot_max_deg = 0;
};
/// Throws when delta < 1 or delta >= the trajectory length.
RpeResult relativePoseError(const std::vector<Pose>& est, const std::vector<Pose>& gt, int delta = 1);

/// The paper's protocol: the KITTI devkit error (kitti_odometry.hpp) with one
/// segment length and a start at every frame. For every start frame i, the
/// first frame j whose ground-truth path length from i reaches `segment_m`;
/// the relative-pose error E_ij = (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j) in
/// translation (100 |t(E_ij)| / segment_m, %) and rotation (angle / segment_m,
/// deg per m), averaged over the pairs. pairs == 0 (and zero errors) when the
/// path is shorter than `segment_m`.
struct SegmentErrorResult {
  double segment_m = 100;
  int pairs = 0;
  double trans_pct_mean = 0;      ///< mean of 100 |t(E_ij)| / dist_ij
  double rot_deg_per_m_mean = 0;  ///< mean of angle(E_ij) / dist_ij
};
/// Throws when segment_m <= 0.
SegmentErrorResult segmentError(const std::vector<Pose>& est, const std::vector<Pose>& gt, double segment_m = 100.0);

/// Per-frame error summary of a scalar series e_k (e.g. speed error).
struct SeriesSummary {
  double rms = 0;      ///< sqrt(mean e_k^2)
  double mean = 0;     ///< mean e_k (signed)
  double max_abs = 0;  ///< max |e_k|
  double final = 0;    ///< e_{N-1} (signed)
};
SeriesSummary summarize(const std::vector<double>& errors);

/// Speed error per frame: |v_est_k| - |v_gt_k|, m/s.
std::vector<double> speedErrors(const std::vector<Eigen::Vector3d>& v_est, const std::vector<Eigen::Vector3d>& v_gt);

/// Position error per frame, unaligned: |p_est_k - p_gt_k|, m.
std::vector<double> positionErrors(const std::vector<Pose>& est, const std::vector<Pose>& gt);

/// Rotation error angle |Log(q_est^-1 q_gt)|, deg.
double rotationErrorDeg(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_gt);

/// Log of a unit quaternion, rotation vector with angle in [0, pi] (q and -q
/// give the same result).
Eigen::Vector3d logQuaternion(const Eigen::Quaterniond& q);

/// Normalised estimation error squared of a 6-dof pose in the filter's error
/// convention: e = [dp; dth], dp = p_gt - p_est, dth = Log(q_est^-1 q_gt),
/// nees = e^T P^-1 e with P the 6x6 covariance of [dp; dth] in that order.
/// Consistent filters give E[nees] = 6. Returns NaN when P is not positive
/// definite.
double poseNees(const Pose& est, const Pose& gt, const Eigen::Matrix<double, 6, 6>& P);

}  // namespace fcvio::eval
