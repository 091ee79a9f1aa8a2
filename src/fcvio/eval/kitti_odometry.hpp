#pragma once
// The KITTI odometry benchmark's error protocol (devkit evaluate_odometry.cpp,
// calcSequenceErrors) and the paper's 100 m variant of it. Pure functions on
// equal-length pose sequences (index k of the estimate matched to index k of
// the ground truth); no I/O.
//
// For every start frame `first` = 0, step, 2 step, ... and every length L:
//  - dist_k = cumulative ground-truth path length (devkit trajectoryDistances);
//  - last = the first frame >= first with dist_last - dist_first >= L
//    (devkit lastFrameFromSegmentLength); the pair is skipped when no such
//    frame exists. kDevkitFloat uses the devkit's own test, in float:
//    dist_last > dist_first + L (they differ only on an exact tie);
//  - E = (est_first^-1 est_last)^-1 (gt_first^-1 gt_last) on the 4x4 matrices
//    as read from the files (the devkit's order; its inverse
//    (gt_first^-1 gt_last)^-1 (est_first^-1 est_last) has the same angle and
//    translation norm);
//  - t_err = |t(E)| / L, r_err = acos(clamp(0.5 (tr R(E) - 1), -1, 1)) / L
//    (rad/m). The divisor is the nominal L, not the travelled distance.
// Means are over all (first, L) pairs; reported as % and deg/m.
//
// Precision: the devkit keeps distances and per-pair errors in float. That is
// visible in the 4th digit (sequence 00, ORB-SLAM2: rotation 0.002534 deg/m
// with float as published, 0.002533 in double), so Precision::kDevkitFloat
// reproduces it and is the default of the devkit protocol. Passing the raw
// matrices (not orthonormalised poses) matters at the same level: the KITTI
// ground truth has 7 significant digits.

#include <Eigen/Core>
#include <vector>

#include "fcvio/core/types.hpp"

namespace fcvio::eval {

/// Which (first, length) pairs are evaluated.
struct SegmentProtocol {
  enum class Precision {
    kDouble,       ///< everything in double
    kDevkitFloat,  ///< float distances, float per-pair errors, as the devkit
  };
  int step_frames = 10;  ///< start-frame step (devkit: 10, one second at 10 Hz)
  std::vector<double> lengths_m{100, 200, 300, 400, 500, 600, 700, 800};
  Precision precision = Precision::kDevkitFloat;

  /// The KITTI devkit: step 10, lengths 100..800 m, float.
  static SegmentProtocol kittiDevkit() { return {}; }
  /// The paper: 100 m only, starting at every frame, double.
  static SegmentProtocol paper100m() { return {1, {100.0}, Precision::kDouble}; }
};

/// One evaluated pair.
struct SegmentPairError {
  int first = 0;        ///< start frame
  int last = 0;         ///< end frame
  double length_m = 0;  ///< nominal segment length L
  double t_err = 0;     ///< |t(E)| / L, m/m
  double r_err = 0;     ///< angle(E) / L, rad/m
};

/// Means over a set of pairs.
struct SegmentMeans {
  double length_m = 0;  ///< the length (0 for the mean over all lengths)
  int pairs = 0;
  double trans_pct = 0;      ///< 100 * mean t_err, %
  double rot_deg_per_m = 0;  ///< mean r_err in deg/m
};

/// The protocol's result: overall means, and per length (one entry per
/// protocol length, in order, pairs == 0 where no segment was long enough).
/// All means are 0 when pairs == 0.
struct KittiOdometryResult {
  int pairs = 0;
  double trans_pct = 0;      ///< mean translation error, % (devkit "t_err" * 100)
  double rot_deg_per_m = 0;  ///< mean rotation error, deg/m
  std::vector<SegmentMeans> per_length;
  int sequences = 1;  ///< sequences pooled
};

/// Every pair of one sequence, on 4x4 pose matrices T_w_x (bottom row 0 0 0 1;
/// the 3x4 of a KITTI line). Throws fcvio::Error on unequal lengths, fewer
/// than 2 poses, step < 1, an empty length list or a length <= 0.
std::vector<SegmentPairError> segmentPairErrors(const std::vector<Eigen::Matrix4d>& est,
                                                const std::vector<Eigen::Matrix4d>& gt,
                                                const SegmentProtocol& protocol = {});
/// The same on poses (converted with Pose::matrix()).
std::vector<SegmentPairError> segmentPairErrors(const std::vector<Pose>& est, const std::vector<Pose>& gt,
                                                const SegmentProtocol& protocol = {});
/// Pose matrices of poses.
std::vector<Eigen::Matrix4d> poseMatrices(const std::vector<Pose>& traj);

/// Means of a set of pairs (pooled: every pair counts once) for `protocol`'s lengths.
KittiOdometryResult summarizeSegmentPairs(const std::vector<SegmentPairError>& pairs,
                                          const SegmentProtocol& protocol = {});

/// The protocol on one sequence.
KittiOdometryResult kittiOdometryError(const std::vector<Eigen::Matrix4d>& est, const std::vector<Eigen::Matrix4d>& gt,
                                       const SegmentProtocol& protocol = {});
KittiOdometryResult kittiOdometryError(const std::vector<Pose>& est, const std::vector<Pose>& gt,
                                       const SegmentProtocol& protocol = {});

/// One sequence: estimate and ground truth pose matrices.
struct SequencePair {
  std::vector<Eigen::Matrix4d> est;
  std::vector<Eigen::Matrix4d> gt;
};
/// Several sequences pooled as the devkit does for its overall numbers: the
/// pairs of all sequences together, each pair weighted equally. Throws on an
/// empty list or any invalid sequence.
KittiOdometryResult kittiOdometryError(const std::vector<SequencePair>& sequences,
                                       const SegmentProtocol& protocol = {});

/// Cumulative path length of the positions, dist[0] = 0 (devkit
/// trajectoryDistances; kDevkitFloat accumulates in float as it does).
std::vector<double> cumulativeDistances(const std::vector<Eigen::Matrix4d>& traj,
                                        SegmentProtocol::Precision precision = SegmentProtocol::Precision::kDouble);

}  // namespace fcvio::eval
