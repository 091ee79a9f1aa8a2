// Ground-truth trajectories: analytic derivatives against finite differences,
// segment geometry, and the pose-sequence spline.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fcvio/core/error.hpp"
#include "fcvio/geometry/so3.hpp"
#include "fcvio/sim/pose_spline.hpp"
#include "fcvio/sim/trajectory.hpp"
#include "sim_test_helpers.hpp"

namespace fcvio::sim {
namespace {

constexpr double kPi = std::numbers::pi;

/// Checks v, a and omega of `traj` against central differences at tau.
void expectDerivativesMatch(const Trajectory& traj, double tau, double tol_v, double tol_a, double tol_w) {
  const double h = 1e-4;
  const TrajectoryState s = traj.evaluateRelative(tau);
  const TrajectoryState sp = traj.evaluateRelative(tau + h), sm = traj.evaluateRelative(tau - h);
  const Eigen::Vector3d v_fd = (sp.T_w_i.p - sm.T_w_i.p) / (2.0 * h);
  const Eigen::Vector3d a_fd = (sp.v_w - sm.v_w) / (2.0 * h);
  const Eigen::Vector3d w_fd = geometry::logQuat(sm.T_w_i.q.conjugate() * sp.T_w_i.q) / (2.0 * h);
  EXPECT_LT((v_fd - s.v_w).norm(), tol_v) << "tau " << tau;
  EXPECT_LT((a_fd - s.a_w).norm(), tol_a) << "tau " << tau;
  EXPECT_LT((w_fd - s.omega_i).norm(), tol_w) << "tau " << tau;
}

TEST(SegmentTrajectory, DerivativesMatchFiniteDifferences) {
  const SegmentTrajectory traj = makeTrajectory(demoSimParams());
  ASSERT_GT(traj.durationSeconds(), 50.0);
  for (double tau = -1.0; tau < traj.durationSeconds() + 1.0; tau += 0.173)
    expectDerivativesMatch(traj, tau, 1e-6, 2e-4, 1e-6);
}

TEST(SegmentTrajectory, BodyXIsAlongVelocity) {
  const SegmentTrajectory traj = makeTrajectory(demoSimParams());
  for (double tau = 0.0; tau < 40.0; tau += 1.3) {
    const TrajectoryState s = traj.evaluateRelative(tau);
    const Eigen::Vector3d v_i = s.T_w_i.q.conjugate() * s.v_w;  // car drives along +x_i
    EXPECT_NEAR(v_i.y(), 0.0, 1e-9);
    EXPECT_NEAR(v_i.z(), 0.0, 1e-9);
    EXPECT_GE(v_i.x(), 0.0);
  }
}

TEST(SegmentTrajectory, ConstantRateTurnIsAQuarterCircle) {
  const SimTrajectoryParams p = fcvio::sim::test::quarterTurnAt10mps();
  const SegmentTrajectory traj(p, 0);
  EXPECT_NEAR(traj.durationSeconds(), 20.0 * kPi / 2.0 / 10.0, 1e-12);
  const TrajectoryState mid = traj.evaluateRelative(1.0);
  EXPECT_NEAR(mid.omega_i.z(), 0.5, 1e-12);
  EXPECT_NEAR(mid.a_w.norm(), 100.0 / 20.0, 1e-9);  // centripetal v^2 / R
  const TrajectoryState end = traj.evaluateRelative(traj.durationSeconds());
  EXPECT_NEAR(end.T_w_i.p.x(), 20.0, 1e-9);  // left turn from heading +x: centre at (0, R)
  EXPECT_NEAR(end.T_w_i.p.y(), 20.0, 1e-9);
  EXPECT_NEAR(geometry::logQuat(end.T_w_i.q).z(), kPi / 2.0, 1e-12);
}

TEST(SegmentTrajectory, RampedTurnKeepsTheAngleAndIsSmooth) {
  SimTrajectoryParams p;
  p.initial_speed_mps = 8.0;
  p.turn_ramp_s = 1.5;
  p.undulation_amplitude_m = 0.0;
  p.segments = {makeSegment("straight", 2.0), makeSegment("turn", 0.0, -120.0, 15.0), makeSegment("straight", 2.0)};
  const SegmentTrajectory traj(p, 0);
  const TrajectoryState end = traj.evaluateRelative(traj.durationSeconds());
  EXPECT_NEAR(std::atan2(end.v_w.y(), end.v_w.x()), -120.0 * kPi / 180.0, 1e-12);
  // The yaw rate is continuous: no jump across the segment boundaries.
  for (const double t : {2.0, traj.durationSeconds() - 2.0}) {
    EXPECT_NEAR(traj.evaluateRelative(t - 1e-7).omega_i.z(), traj.evaluateRelative(t + 1e-7).omega_i.z(), 1e-6);
  }
  for (double tau = 0.0; tau < traj.durationSeconds(); tau += 0.05) expectDerivativesMatch(traj, tau, 1e-6, 2e-4, 1e-6);
}

TEST(SegmentTrajectory, SpeedChangeReachesTargetSmoothly) {
  SimTrajectoryParams p;
  p.initial_speed_mps = 4.0;
  p.undulation_amplitude_m = 0.0;
  p.segments = {makeSegment("speed_change", 5.0, 0.0, 25.0, 14.0)};
  const SegmentTrajectory traj(p, 0);
  EXPECT_NEAR(traj.evaluateRelative(5.0).v_w.x(), 14.0, 1e-12);
  EXPECT_NEAR(traj.evaluateRelative(5.0).T_w_i.p.x(), 0.5 * (4.0 + 14.0) * 5.0, 1e-9);
  EXPECT_NEAR(traj.evaluateRelative(0.0).a_w.x(), 0.0, 1e-12);  // minimum jerk: zero acceleration at the ends
  EXPECT_NEAR(traj.evaluateRelative(5.0).a_w.x(), 0.0, 1e-12);
  EXPECT_NEAR(traj.evaluateRelative(2.5).a_w.x(), 1.875 * 10.0 / 5.0, 1e-12);  // peak 15/8 dv/T
}

TEST(SegmentTrajectory, StopStandsStillAndMustStartAtRest) {
  SimTrajectoryParams p;
  p.initial_speed_mps = 0.0;
  p.segments = {makeSegment("stop", 3.0)};
  const SegmentTrajectory traj(p, 0);
  EXPECT_EQ(traj.evaluateRelative(1.0).v_w.norm(), 0.0);
  EXPECT_EQ(traj.evaluateRelative(1.0).omega_i.norm(), 0.0);
  p.initial_speed_mps = 5.0;
  EXPECT_THROW(SegmentTrajectory(p, 0), Error);
  p.segments = {makeSegment("hover", 3.0)};
  EXPECT_THROW(SegmentTrajectory(p, 0), Error);
}

TEST(SegmentTrajectory, AbsoluteTimeUsesTheStart) {
  SimParams p = demoSimParams();
  p.t0_ns = 1317384506000000000;  // a KITTI-like epoch: relative time keeps ns precision
  const SegmentTrajectory traj = makeTrajectory(p);
  EXPECT_EQ(traj.startTime(), p.t0_ns);
  const TrajectoryState a = traj.evaluate(p.t0_ns + 1234567890);
  const TrajectoryState b = traj.evaluateRelative(nsToSeconds(1234567890));
  EXPECT_EQ(a.T_w_i.p, b.T_w_i.p);
}

TEST(PoseSplineTrajectory, InterpolatesADriveAndItsDerivatives) {
  const SegmentTrajectory truth = makeTrajectory(demoSimParams());
  std::vector<StampedPose> poses;
  for (TimestampNs t = 0; t <= truth.endTime(); t += 100'000'000) poses.push_back({t, truth.evaluate(t).T_w_i});
  const PoseSplineTrajectory spline(poses);
  EXPECT_EQ(spline.startTime(), 0);
  // Exact at the knots.
  for (std::size_t k = 0; k < poses.size(); k += 37) {
    const TrajectoryState s = spline.evaluate(poses[k].t_ns);
    EXPECT_LT((s.T_w_i.p - poses[k].pose.p).norm(), 1e-9);
    EXPECT_LT(test::angleBetween(s.T_w_i.q, poses[k].pose.q), 1e-9);
  }
  // Close to the generating drive between knots, derivatives included.
  double max_p = 0.0, max_v = 0.0, max_w = 0.0;
  for (double tau = 0.5; tau < 60.0; tau += 0.0731) {
    const TrajectoryState s = spline.evaluateRelative(tau), g = truth.evaluateRelative(tau);
    max_p = std::max(max_p, (s.T_w_i.p - g.T_w_i.p).norm());
    max_v = std::max(max_v, (s.v_w - g.v_w).norm());
    max_w = std::max(max_w, (s.omega_i - g.omega_i).norm());
    expectDerivativesMatch(spline, tau, 1e-6, 1e-3, 1e-6);
  }
  EXPECT_LT(max_p, 0.01);
  EXPECT_LT(max_v, 0.05);
  EXPECT_LT(max_w, 0.01);
}

TEST(PoseSplineTrajectory, AngularRateIsContinuousAtKnots) {
  std::vector<StampedPose> poses;
  for (int k = 0; k < 6; ++k) {
    Pose T;
    T.q = geometry::fromRollPitchYaw(0.1 * k, -0.05 * k * k, 0.4 * k);
    T.p = Eigen::Vector3d(k, 0.5 * k * k, 0.0);
    poses.push_back({k * 150'000'000LL + (k % 2) * 20'000'000LL, T});  // uneven steps
  }
  const PoseSplineTrajectory spline(poses);
  for (std::size_t k = 1; k + 1 < poses.size(); ++k) {
    const double tau = nsToSeconds(poses[k].t_ns - poses[0].t_ns);
    const TrajectoryState l = spline.evaluateRelative(tau - 1e-9), r = spline.evaluateRelative(tau + 1e-9);
    EXPECT_LT((l.omega_i - r.omega_i).norm(), 1e-6);
    EXPECT_LT((l.a_w - r.a_w).norm(), 1e-5);  // C2 position: only the jerk (x 2 ns) remains
  }
}

TEST(PoseSplineTrajectory, RejectsBadInput) {
  EXPECT_THROW(PoseSplineTrajectory(std::vector<StampedPose>{{0, Pose{}}}), Error);
  EXPECT_THROW(PoseSplineTrajectory(std::vector<StampedPose>{{5, Pose{}}, {5, Pose{}}}), Error);
  const PoseSplineTrajectory two(
      {{0, Pose{}}, {1'000'000'000, Pose{Eigen::Quaterniond::Identity(), Eigen::Vector3d(2, 0, 0)}}});
  EXPECT_NEAR(two.evaluateRelative(0.5).T_w_i.p.x(), 1.0, 1e-12);
  EXPECT_NEAR(two.evaluateRelative(2.0).T_w_i.p.x(), 4.0, 1e-12);  // extrapolates at the end velocity
}

}  // namespace
}  // namespace fcvio::sim
