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
      std::vector<SequencePair>{{poseMatrices(a.est), poseMatrices(a.gt)},
                                {poseMatrices(b.est), poseMatrices(b.gt)}},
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
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sequence 1"), std::string::npos) << e.what();
  }
}

TEST(EvalPaperProtocol, HundredMetresFromEveryFrame) {
  const Straight s = straight(1001, 1.01, 2e-4);
  const KittiOdometryResult r = kittiOdometryError(s.est, s.gt, SegmentProtocol::paper100m());
  EXPECT_EQ(r.pairs, 901);  // starts 0..900
  const Straight scaled = straight(1001, 1.01);
  EXPECT_NEAR(kittiOdometryError(scaled.est, scaled.gt, SegmentProtocol::paper100m()).trans_pct,
              1.0, 1e-9);
  EXPECT_NEAR(r.rot_deg_per_m, 2e-4 * kRadToDeg, 1e-9);
  // segmentError is the same protocol.
  const SegmentErrorResult seg = segmentError(s.est, s.gt, 100.0);
  EXPECT_EQ(seg.pairs, r.pairs);
  EXPECT_DOUBLE_EQ(seg.trans_pct_mean, r.trans_pct);
  EXPECT_DOUBLE_EQ(seg.rot_deg_per_m_mean, r.rot_deg_per_m);
}

}  // namespace
}  // namespace fcvio::eval
