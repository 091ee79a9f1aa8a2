#pragma once
// Every trajectory metric of one (estimate, ground truth) pair at once: the
// ATE after an SE3 / Sim3 / no alignment, the RPE over a frame delta, the
// KITTI devkit protocol and the paper's 100 m protocol. What `fcvio eval`
// prints.
//
// The relative metrics (RPE, devkit, 100 m) are invariant to a rigid
// alignment; they are computed on the aligned estimate, so that with kSim3 the
// estimate's scale is corrected first (monocular-style evaluation) and with
// kSE3 / kNone they equal the devkit's numbers on the raw files.

#include <string>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/eval/association.hpp"
#include "fcvio/eval/kitti_odometry.hpp"
#include "fcvio/eval/metrics.hpp"

namespace fcvio::eval {

struct EvaluationOptions {
  Alignment alignment = Alignment::kSE3;
  int rpe_delta = 1;  ///< RPE frame delta (evo_rpe's default: 1 frame)
  SegmentProtocol devkit = SegmentProtocol::kittiDevkit();
  SegmentProtocol paper = SegmentProtocol::paper100m();
};

struct TrajectoryEvaluation {
  int poses = 0;             ///< matched poses evaluated
  double path_length_m = 0;  ///< ground-truth path length over them
  Alignment alignment = Alignment::kSE3;
  AteResult ate;
  RpeResult rpe;               ///< zero pairs when there are fewer than rpe_delta + 1 poses
  KittiOdometryResult devkit;  ///< KITTI devkit protocol (pairs == 0 when shorter than 100 m)
  KittiOdometryResult paper;   ///< the paper's 100 m protocol
};

/// Equal-length pose sequences, index k matched to index k. Throws
/// fcvio::Error on unequal lengths, fewer than 2 poses or rpe_delta < 1.
TrajectoryEvaluation evaluateTrajectory(const std::vector<Pose>& est, const std::vector<Pose>& gt,
                                        const EvaluationOptions& options = {});

/// Time-associated trajectories (associateByTime): the pairs it found.
/// Throws when fewer than 2 poses were matched.
TrajectoryEvaluation evaluateTrajectory(const MatchedTrajectories& matched, const EvaluationOptions& options = {});

/// KITTI pose matrices as read from the files (not orthonormalised): the devkit
/// and 100 m protocols run on the matrices (as the devkit does; with kSim3 on
/// the scaled matrices), the ATE and RPE on their poses.
TrajectoryEvaluation evaluateTrajectory(const std::vector<Eigen::Matrix4d>& est, const std::vector<Eigen::Matrix4d>& gt,
                                        const EvaluationOptions& options = {});

/// S applied to whole poses: q' = S.q q, p' = S.scale (S.q p) + S.p.
std::vector<Pose> applySimilarity(const Similarity& S, const std::vector<Pose>& traj);

/// "se3", "sim3", "none" (and the inverse; throws fcvio::Error on anything else).
const char* alignmentName(Alignment alignment);
Alignment parseAlignment(const std::string& name);

}  // namespace fcvio::eval
