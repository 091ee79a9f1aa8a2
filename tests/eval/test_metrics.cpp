// Metrics against analytic cases.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "fcvio/core/error.hpp"
#include "fcvio/eval/metrics.hpp"

namespace fcvio::eval {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Quaterniond rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

/// A curved 3-D drive with turning attitude, n poses.
std::vector<Pose> curvedTrajectory(int n = 50) {
  std::vector<Pose> traj;
  for (int k = 0; k < n; ++k) {
    const double s = 0.1 * k;
    Pose T;
    T.p = Eigen::Vector3d(10.0 * std::sin(s), 8.0 * (1.0 - std::cos(s)), 0.3 * s * s);
    T.q = rot(s, Eigen::Vector3d(0.1, 0.2, 1.0));
    traj.push_back(T);
  }
  return traj;
}

std::vector<Pose> transformed(const std::vector<Pose>& traj, const Pose& S, double scale = 1.0) {
  std::vector<Pose> out;
  for (const Pose& T : traj) out.push_back({S.q * T.q, scale * (S.q * T.p) + S.p});
  return out;
}

TEST(EvalAte, IdentityGivesZero) {
  const auto gt = curvedTrajectory();
  for (Alignment a : {Alignment::kNone, Alignment::kSE3, Alignment::kSim3}) {
    const AteResult r = absoluteTrajectoryError(gt, gt, a);
    EXPECT_NEAR(r.rmse_m, 0.0, 1e-9);
    EXPECT_NEAR(r.max_m, 0.0, 1e-9);
    EXPECT_NEAR(r.rmse_unaligned_m, 0.0, 1e-12);
    EXPECT_NEAR(r.alignment.scale, 1.0, 1e-9);
  }
}

TEST(EvalAte, ConstantOffsetIsRemovedBySe3) {
  const auto gt = curvedTrajectory();
  const auto est = transformed(gt, {Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, -2, 3)});
  const AteResult raw = absoluteTrajectoryError(est, gt, Alignment::kNone);
  EXPECT_NEAR(raw.rmse_m, std::sqrt(14.0), 1e-9);
  EXPECT_NEAR(raw.median_m, std::sqrt(14.0), 1e-9);
  const AteResult r = absoluteTrajectoryError(est, gt, Alignment::kSE3);
  EXPECT_NEAR(r.rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(r.rmse_unaligned_m, std::sqrt(14.0), 1e-9);
  EXPECT_NEAR((r.alignment.p - Eigen::Vector3d(-1, 2, -3)).norm(), 0.0, 1e-9);
}

TEST(EvalAte, RigidTransformIsRemovedAndRecovered) {
  const auto gt = curvedTrajectory();
  const Pose S{rot(0.7, Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(5, 6, -7)};
  const auto est = transformed(gt, S);
  EXPECT_GT(absoluteTrajectoryError(est, gt, Alignment::kNone).rmse_m, 1.0);
  const AteResult r = absoluteTrajectoryError(est, gt, Alignment::kSE3);
  EXPECT_NEAR(r.rmse_m, 0.0, 1e-8);
  // The alignment is the inverse of S.
  EXPECT_NEAR(r.alignment.q.angularDistance(S.q.conjugate()), 0.0, 1e-9);
  EXPECT_NEAR(r.alignment.scale, 1.0, 1e-12);
}

TEST(EvalAte, ScaleIsRemovedOnlyBySim3) {
  const auto gt = curvedTrajectory();
  const Pose S{rot(-0.4, Eigen::Vector3d(0, 1, 1)), Eigen::Vector3d(1, 1, 1)};
  const auto est = transformed(gt, S, 2.5);
  const AteResult se3 = absoluteTrajectoryError(est, gt, Alignment::kSE3);
  EXPECT_GT(se3.rmse_m, 1.0);
  const AteResult sim3 = absoluteTrajectoryError(est, gt, Alignment::kSim3);
  EXPECT_NEAR(sim3.rmse_m, 0.0, 1e-8);
  EXPECT_NEAR(sim3.alignment.scale, 1.0 / 2.5, 1e-9);
}

TEST(EvalAte, StampedOverloadMatches) {
  const auto gt = curvedTrajectory();
  const auto est = transformed(gt, {Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 1)});
  std::vector<StampedPose> se, sg;
  for (std::size_t k = 0; k < gt.size(); ++k) {
    sg.push_back({static_cast<TimestampNs>(k) * 100'000'000, gt[k]});
    se.push_back({static_cast<TimestampNs>(k) * 100'000'000, est[k]});
  }
  EXPECT_NEAR(absoluteTrajectoryError(se, sg, Alignment::kNone).rmse_m, 1.0, 1e-12);
  EXPECT_EQ(toPoses(se).size(), se.size());
  se[3].t_ns += 1;  // mismatched timestamps
  EXPECT_THROW(absoluteTrajectoryError(se, sg), Error);
}

TEST(EvalInputs, BadInputsThrow) {
  const auto gt = curvedTrajectory(10);
  const std::vector<Pose> shorter(gt.begin(), gt.begin() + 9);
  const std::vector<Pose> one(gt.begin(), gt.begin() + 1);
  EXPECT_THROW(absoluteTrajectoryError(shorter, gt), Error);
  EXPECT_THROW(absoluteTrajectoryError(one, one), Error);
  EXPECT_THROW(finalDrift(shorter, gt), Error);
  EXPECT_THROW(finalDrift(one, one), Error);
  EXPECT_THROW(relativePoseError(shorter, gt), Error);
  EXPECT_THROW(relativePoseError(gt, gt, 0), Error);
  EXPECT_THROW(relativePoseError(gt, gt, 10), Error);
  EXPECT_THROW(segmentError(gt, gt, 0.0), Error);
  EXPECT_THROW(positionErrors(shorter, gt), Error);
  EXPECT_THROW(speedErrors({Eigen::Vector3d::Zero()}, {Eigen::Vector3d::Zero()}), Error);
}

TEST(EvalDrift, StraightLineWithKnownEndOffset) {
  // 100 m straight along x in 101 poses; the estimate ends 2 m off sideways.
  std::vector<Pose> gt, est;
  for (int k = 0; k <= 100; ++k) {
    Pose T;
    T.p = Eigen::Vector3d(k, 0, 0);
    gt.push_back(T);
    T.p.y() = 0.02 * k;
    est.push_back(T);
  }
  est.back().q = rot(3.0 * kPi / 180.0, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(pathLength(gt), 100.0, 1e-12);
  const DriftResult d = finalDrift(est, gt);
  EXPECT_NEAR(d.path_length_m, 100.0, 1e-12);
  EXPECT_NEAR(d.end_error_m, 2.0, 1e-12);
  EXPECT_NEAR(d.final_drift_pct, 2.0, 1e-12);
  EXPECT_NEAR(d.rotation_error_end_deg, 3.0, 1e-9);
}

TEST(EvalDrift, ZeroPathGivesNan) {
  const std::vector<Pose> still(5);
  EXPECT_TRUE(std::isnan(finalDrift(still, still).final_drift_pct));
}

TEST(EvalRpe, IdentityAndGlobalTransformGiveZero) {
  const auto gt = curvedTrajectory();
  const auto est = transformed(gt, {rot(1.0, Eigen::Vector3d(1, 0, 0)), Eigen::Vector3d(3, 2, 1)});
  for (int d : {1, 5, 49}) {
    const RpeResult r = relativePoseError(est, gt, d);
    EXPECT_EQ(r.pairs, 50 - d);
    EXPECT_NEAR(r.trans_rmse_m, 0.0, 1e-9);
    EXPECT_NEAR(r.rot_rmse_deg, 0.0, 1e-6);
  }
}

TEST(EvalRpe, ConstantStepErrorIsMeasured) {
  // Ground truth moves 1 m per frame along x; the estimate 1.1 m per frame.
  std::vector<Pose> gt, est;
  for (int k = 0; k < 20; ++k) {
    Pose T;
    T.p = Eigen::Vector3d(k, 0, 0);
    gt.push_back(T);
    T.p.x() = 1.1 * k;
    est.push_back(T);
  }
  const RpeResult r1 = relativePoseError(est, gt, 1);
  EXPECT_NEAR(r1.trans_rmse_m, 0.1, 1e-12);
  EXPECT_NEAR(r1.trans_max_m, 0.1, 1e-12);
  EXPECT_NEAR(relativePoseError(est, gt, 4).trans_mean_m, 0.4, 1e-12);
  const SegmentErrorResult seg = segmentError(est, gt, 10.0);
  EXPECT_EQ(seg.pairs, 10);  // start frames 0..9 reach 10 m by frame 19
  EXPECT_NEAR(seg.trans_pct_mean, 10.0, 1e-9);
  EXPECT_NEAR(seg.rot_deg_per_m_mean, 0.0, 1e-12);
  EXPECT_EQ(segmentError(est, gt, 100.0).pairs, 0);
}

TEST(EvalSeries, SpeedAndPositionErrors) {
  const std::vector<Eigen::Vector3d> v_gt{{10, 0, 0}, {0, 10, 0}, {6, 8, 0}};
  const std::vector<Eigen::Vector3d> v_est{{11, 0, 0}, {0, -10, 0}, {3, 4, 0}};
  const std::vector<double> e = speedErrors(v_est, v_gt);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_DOUBLE_EQ(e[0], 1.0);
  EXPECT_DOUBLE_EQ(e[1], 0.0);
  EXPECT_DOUBLE_EQ(e[2], -5.0);
  const SeriesSummary s = summarize(e);
  EXPECT_NEAR(s.rms, std::sqrt(26.0 / 3.0), 1e-12);
  EXPECT_NEAR(s.mean, -4.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.max_abs, 5.0);
  EXPECT_DOUBLE_EQ(s.final, -5.0);

  std::vector<Pose> a(2), b(2);
  b[1].p = Eigen::Vector3d(3, 4, 0);
  const std::vector<double> pe = positionErrors(a, b);
  EXPECT_DOUBLE_EQ(pe[0], 0.0);
  EXPECT_DOUBLE_EQ(pe[1], 5.0);
}

TEST(EvalRotation, LogAndAngle) {
  EXPECT_NEAR(logQuaternion(Eigen::Quaterniond::Identity()).norm(), 0.0, 1e-15);
  const Eigen::Vector3d w(0.3, -0.2, 0.5);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(w.norm(), w.normalized()));
  EXPECT_NEAR((logQuaternion(q) - w).norm(), 0.0, 1e-12);
  Eigen::Quaterniond qn = q;
  qn.coeffs() = -qn.coeffs();
  EXPECT_NEAR((logQuaternion(qn) - w).norm(), 0.0, 1e-12);
  EXPECT_NEAR(rotationErrorDeg(Eigen::Quaterniond::Identity(), rot(kPi, Eigen::Vector3d::UnitY())), 180.0, 1e-9);
  EXPECT_NEAR(rotationErrorDeg(rot(0.1, Eigen::Vector3d::UnitZ()), rot(0.3, Eigen::Vector3d::UnitZ())),
              0.2 * 180.0 / kPi, 1e-9);
}

TEST(EvalNees, MatchesHandComputedValue) {
  Pose est, gt;
  gt.p = Eigen::Vector3d(0.2, 0, 0);
  gt.q = rot(0.01, Eigen::Vector3d::UnitZ());
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
  P.diagonal() << 0.01, 0.01, 0.01, 1e-4, 1e-4, 1e-4;
  // (0.2^2 / 0.01) + (0.01^2 / 1e-4) = 4 + 1.
  EXPECT_NEAR(poseNees(est, gt, P), 5.0, 1e-9);
  // The rotation error is in the estimate's (right, body) frame.
  est.q = rot(kPi / 2, Eigen::Vector3d::UnitX());
  gt.q = est.q * rot(0.01, Eigen::Vector3d::UnitZ());
  P.diagonal() << 0.01, 0.01, 0.01, 1e-2, 1e-2, 1e-4;
  EXPECT_NEAR(poseNees(est, gt, P), 5.0, 1e-9);
  EXPECT_TRUE(std::isnan(poseNees(est, gt, Eigen::Matrix<double, 6, 6>::Zero())));
}

}  // namespace
}  // namespace fcvio::eval
