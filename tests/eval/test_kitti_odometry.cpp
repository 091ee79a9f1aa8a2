// The KITTI devkit protocol, the paper's 100 m protocol, time association and
// evaluateTrajectory on analytic cases.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "fcvio/core/error.hpp"
#include "fcvio/eval/association.hpp"
#include "fcvio/eval/evaluate.hpp"
#include "fcvio/eval/kitti_odometry.hpp"
#include "fcvio/eval/metrics.hpp"

namespace fcvio::eval {
namespace {

using Precision = SegmentProtocol::Precision;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// n poses 1 m apart along x; the estimate's positions scaled by `scale` and
/// its yaw growing by `yaw_per_frame` rad per frame.
struct Straight {
  std::vector<Pose> gt, est;
};
Straight straight(int n, double scale, double yaw_per_frame = 0.0) {
  Straight s;
  for (int k = 0; k < n; ++k) {
    Pose T;
    T.p = Eigen::Vector3d(k, 0, 0);
    s.gt.push_back(T);
    T.p *= scale;
    T.q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_per_frame * k, Eigen::Vector3d::UnitZ()));
    s.est.push_back(T);
  }
  return s;
}

SegmentProtocol devkitIn(Precision p) {
  SegmentProtocol protocol = SegmentProtocol::kittiDevkit();
  protocol.precision = p;
  return protocol;
}

TEST(EvalKittiDevkit, ProtocolConstants) {
  const SegmentProtocol k = SegmentProtocol::kittiDevkit();
  EXPECT_EQ(k.step_frames, 10);
  EXPECT_EQ(k.lengths_m, (std::vector<double>{100, 200, 300, 400, 500, 600, 700, 800}));
  EXPECT_EQ(k.precision, Precision::kDevkitFloat);
  const SegmentProtocol p = SegmentProtocol::paper100m();
  EXPECT_EQ(p.step_frames, 1);
  EXPECT_EQ(p.lengths_m, std::vector<double>{100});
}

TEST(EvalKittiDevkit, PerfectEstimateGivesZeroAndCountsPairs) {
  // 1001 poses, 1000 m: start frames 0, 10, ... with first + L <= 1000 (double,
  // ties reach L) give 91 + 81 + ... + 21 = 448 pairs.
  const Straight s = straight(1001, 1.0);
  const KittiOdometryResult r = kittiOdometryError(s.gt, s.gt, devkitIn(Precision::kDouble));
  EXPECT_EQ(r.pairs, 448);
  ASSERT_EQ(r.per_length.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(r.per_length[i].length_m, 100.0 * static_cast<double>(i + 1));
    EXPECT_EQ(r.per_length[i].pairs, 91 - 10 * static_cast<int>(i));
  }
  EXPECT_NEAR(r.trans_pct, 0.0, 1e-12);
  EXPECT_NEAR(r.rot_deg_per_m, 0.0, 1e-9);
}

TEST(EvalKittiDevkit, ScaleErrorIsDividedByTheNominalLength) {
  const Straight s = straight(1001, 1.01);
  const KittiOdometryResult d = kittiOdometryError(s.est, s.gt, devkitIn(Precision::kDouble));
  EXPECT_NEAR(d.trans_pct, 1.0, 1e-9);
  for (const SegmentMeans& m : d.per_length) EXPECT_NEAR(m.trans_pct, 1.0, 1e-9);
  // The devkit's float rule is strict (dist > dist_first + L): the last frame is
  // one further, the error 1 % of L + 1 m over L, and 8 pairs fewer.
  const KittiOdometryResult f = kittiOdometryError(s.est, s.gt, devkitIn(Precision::kDevkitFloat));
  EXPECT_EQ(f.pairs, 440);
  for (const SegmentMeans& m : f.per_length) {
    EXPECT_NEAR(m.trans_pct, (m.length_m + 1.0) / m.length_m, 1e-5) << m.length_m;
  }
}

TEST(EvalKittiDevkit, RotationErrorPerMetre) {
  const double yaw = 1e-4;  // rad per frame = rad per m
  const Straight s = straight(1001, 1.0, yaw);
  const KittiOdometryResult r = kittiOdometryError(s.est, s.gt, devkitIn(Precision::kDouble));
  EXPECT_NEAR(r.rot_deg_per_m, yaw * kRadToDeg, 1e-9);
  const auto pairs = segmentPairErrors(s.est, s.gt, devkitIn(Precision::kDouble));
  ASSERT_EQ(pairs.size(), 448u);
  EXPECT_EQ(pairs.front().first, 0);
  EXPECT_EQ(pairs.front().last, 100);
  EXPECT_NEAR(pairs.front().r_err, yaw, 1e-12);
}

TEST(EvalKittiDevkit, PoolingWeighsEveryPairOnce) {
  const Straight a = straight(1001, 1.01), b = straight(301, 1.03);
  const SegmentProtocol p = devkitIn(Precision::kDouble);
  const KittiOdometryResult ra = kittiOdometryError(a.est, a.gt, p);
  const KittiOdometryResult rb = kittiOdometryError(b.est, b.gt, p);
  const KittiOdometryResult pooled = kittiOdometryError(
      std::vector<SequencePair>{{poseMatrices(a.est), poseMatrices(a.gt)}, {poseMatrices(b.est), poseMatrices(b.gt)}},
      p);
  EXPECT_EQ(rb.pairs, 21 + 11 + 1);
  EXPECT_EQ(pooled.pairs, ra.pairs + rb.pairs);
  EXPECT_EQ(pooled.sequences, 2);
  EXPECT_NEAR(pooled.trans_pct, (ra.pairs * 1.0 + rb.pairs * 3.0) / (ra.pairs + rb.pairs), 1e-9);
  EXPECT_NEAR(pooled.per_length[0].trans_pct, (91 * 1.0 + 21 * 3.0) / 112.0, 1e-9);
  EXPECT_NEAR(pooled.per_length[7].trans_pct, 1.0, 1e-9);  // only the long sequence
}

TEST(EvalKittiDevkit, ShortPathsAndBadInputs) {
  const Straight s = straight(50, 1.0);
  const KittiOdometryResult r = kittiOdometryError(s.est, s.gt);
  EXPECT_EQ(r.pairs, 0);
  EXPECT_EQ(r.trans_pct, 0.0);
  EXPECT_EQ(r.per_length.size(), 8u);
  const std::vector<Pose> shorter(s.gt.begin(), s.gt.begin() + 10);
  EXPECT_THROW(kittiOdometryError(shorter, s.gt), Error);
  EXPECT_THROW(kittiOdometryError(std::vector<Pose>(1), std::vector<Pose>(1)), Error);
  EXPECT_THROW(kittiOdometryError(s.gt, s.gt, SegmentProtocol{0, {100.0}}), Error);
  EXPECT_THROW(kittiOdometryError(s.gt, s.gt, SegmentProtocol{1, {}}), Error);
  EXPECT_THROW(kittiOdometryError(s.gt, s.gt, SegmentProtocol{1, {-5.0}}), Error);
  EXPECT_THROW(kittiOdometryError(std::vector<SequencePair>{}), Error);
  try {
    kittiOdometryError(std::vector<SequencePair>{{poseMatrices(s.gt), poseMatrices(s.gt)},
                                                 {poseMatrices(shorter), poseMatrices(s.gt)}});
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find("sequence 1"), std::string::npos) << e.what(); }
}

TEST(EvalPaperProtocol, HundredMetresFromEveryFrame) {
  const Straight s = straight(1001, 1.01, 2e-4);
  const KittiOdometryResult r = kittiOdometryError(s.est, s.gt, SegmentProtocol::paper100m());
  EXPECT_EQ(r.pairs, 901);  // starts 0..900
  const Straight scaled = straight(1001, 1.01);
  EXPECT_NEAR(kittiOdometryError(scaled.est, scaled.gt, SegmentProtocol::paper100m()).trans_pct, 1.0, 1e-9);
  EXPECT_NEAR(r.rot_deg_per_m, 2e-4 * kRadToDeg, 1e-9);
  // segmentError is the same protocol.
  const SegmentErrorResult seg = segmentError(s.est, s.gt, 100.0);
  EXPECT_EQ(seg.pairs, r.pairs);
  EXPECT_DOUBLE_EQ(seg.trans_pct_mean, r.trans_pct);
  EXPECT_DOUBLE_EQ(seg.rot_deg_per_m_mean, r.rot_deg_per_m);
}

std::vector<StampedPose> stamped(const std::vector<Pose>& poses, TimestampNs t0, TimestampNs dt) {
  std::vector<StampedPose> out;
  for (std::size_t k = 0; k < poses.size(); ++k) { out.push_back({t0 + static_cast<TimestampNs>(k) * dt, poses[k]}); }
  return out;
}

TEST(EvalAssociation, NearestStampWithinTheLimit) {
  // Ground truth at 100 Hz, estimate at 20 Hz 3 ms late: every estimate pose
  // pairs with the ground truth 3 ms before it.
  const Straight g = straight(101, 1.0);
  std::vector<Pose> est_poses;
  for (int k = 0; k < 21; ++k) est_poses.push_back(g.gt[static_cast<std::size_t>(5 * k)]);
  const auto gt = stamped(g.gt, 0, 10'000'000);
  const auto est = stamped(est_poses, 3'000'000, 50'000'000);
  const MatchedTrajectories m = associateByTime(est, gt);
  ASSERT_EQ(m.est.size(), 21u);
  EXPECT_EQ(m.est_total, 21u);
  EXPECT_EQ(m.gt_total, 101u);
  EXPECT_EQ(m.max_abs_dt_ns, 3'000'000);
  for (std::size_t k = 0; k < 21; ++k) {
    EXPECT_EQ(m.gt_index[k], 5 * k);
    EXPECT_EQ(m.est_index[k], k);
    EXPECT_EQ(m.t_ns[k], gt[5 * k].t_ns);
  }
  // The same with the roles swapped (the shorter one is iterated).
  EXPECT_EQ(associateByTime(gt, est).est_index, m.gt_index);
  // A 2 ms limit drops them all; an offset of -3 ms makes them exact.
  EXPECT_TRUE(associateByTime(est, gt, 2'000'000).est.empty());
  EXPECT_EQ(associateByTime(est, gt, 0, -3'000'000).est.size(), 21u);
  EXPECT_THROW(associateByTime(est, gt, -1), Error);
  auto unordered = gt;
  std::swap(unordered[3], unordered[4]);
  EXPECT_THROW(associateByTime(est, unordered), Error);
  EXPECT_TRUE(associateByTime(est, {}).est.empty());
}

TEST(EvalEvaluate, Sim3RemovesScaleFromEveryMetric) {
  const Straight s = straight(1001, 1.0, 0.0);
  // A curved ground truth so that the alignment is well posed.
  std::vector<Pose> gt;
  for (int k = 0; k < 1001; ++k) {
    const double a = 0.002 * k;
    Pose T;
    T.p = Eigen::Vector3d(500.0 * std::sin(a), 500.0 * (1.0 - std::cos(a)), 0.01 * k);
    T.q = Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
    gt.push_back(T);
  }
  Similarity S;
  S.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  S.p = Eigen::Vector3d(4, -5, 6);
  S.scale = 0.5;
  const std::vector<Pose> est = applySimilarity(S, gt);
  EvaluationOptions o;
  o.alignment = Alignment::kSim3;
  const TrajectoryEvaluation sim3 = evaluateTrajectory(est, gt, o);
  EXPECT_EQ(sim3.poses, 1001);
  EXPECT_NEAR(sim3.ate.rmse_m, 0.0, 1e-6);
  EXPECT_NEAR(sim3.ate.alignment.scale, 2.0, 1e-9);
  EXPECT_NEAR(sim3.rpe.trans_rmse_m, 0.0, 1e-6);
  EXPECT_NEAR(sim3.devkit.trans_pct, 0.0, 1e-3);
  EXPECT_NEAR(sim3.paper.trans_pct, 0.0, 1e-6);
  EXPECT_GT(sim3.paper.pairs, 0);
  // SE3 keeps the half scale: 50 % relative translation error.
  o.alignment = Alignment::kSE3;
  const TrajectoryEvaluation se3 = evaluateTrajectory(est, gt, o);
  EXPECT_GT(se3.ate.rmse_m, 10.0);
  EXPECT_NEAR(se3.paper.trans_pct, 50.0, 0.1);
  EXPECT_NEAR(se3.rpe.trans_mean_m, 0.5 * se3.path_length_m / 1000.0, 1e-3);
  EXPECT_THROW(evaluateTrajectory(s.est, gt, EvaluationOptions{Alignment::kSE3, 0}), Error);
  EXPECT_THROW(evaluateTrajectory(MatchedTrajectories{}), Error);
  EXPECT_EQ(parseAlignment("sim3"), Alignment::kSim3);
  EXPECT_STREQ(alignmentName(Alignment::kNone), "none");
  EXPECT_THROW(parseAlignment("affine"), Error);
}

}  // namespace
}  // namespace fcvio::eval
