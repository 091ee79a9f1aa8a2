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

TEST(SegmentTrajectory, ReferenceXIsAlongVelocity) {
  // The road-following reference drives along its x; the body pitches and rolls on top of it.
  const SegmentTrajectory traj = makeTrajectory(demoSimParams());
  for (double tau = 0.0; tau < 40.0; tau += 1.3) {
    const TrajectoryState s = traj.referenceRelative(tau);
    const Eigen::Vector3d v_i = s.T_w_i.q.conjugate() * s.v_w;  // car drives along +x_i
    EXPECT_NEAR(v_i.y(), 0.0, 1e-9);
    EXPECT_NEAR(v_i.z(), 0.0, 1e-9);
    EXPECT_GE(v_i.x(), 0.0);
  }
}

TEST(SegmentTrajectory, RigidBodyOnAFlatRoadIsTheReference) {
  // Every body feature at 0 gives back the trajectory of earlier versions bit for bit.
  const SimParams p = test::legacyWorld(demoSimParams());
  const SegmentTrajectory traj = makeTrajectory(p);
  for (double tau = -1.0; tau < traj.durationSeconds() + 1.0; tau += 0.37) {
    const TrajectoryState a = traj.evaluateRelative(tau), b = traj.referenceRelative(tau);
    EXPECT_EQ(a.T_w_i.p, b.T_w_i.p);
    EXPECT_EQ(a.T_w_i.q.coeffs(), b.T_w_i.q.coeffs());
    EXPECT_EQ(a.v_w, b.v_w);
    EXPECT_EQ(a.a_w, b.a_w);
    EXPECT_EQ(a.omega_i, b.omega_i);
  }
}

/// Body pitch and roll at tau from the full pose: R_ref^T R = Ry(pitch) Rx(roll) when the
/// reference has no roll (crown on the path: no cross-slope roll).
Eigen::Vector2d bodyAngles(const SegmentTrajectory& traj, double tau) {
  const Eigen::Matrix3d R =
      (traj.referenceRelative(tau).T_w_i.q.conjugate() * traj.evaluateRelative(tau).T_w_i.q).toRotationMatrix();
  return {std::asin(-R(2, 0)), std::atan2(R(2, 1), R(2, 2))};
}

SimTrajectoryParams bodyOnly(std::vector<SimSegmentParams> segments, double speed) {
  SimTrajectoryParams p;
  p.initial_speed_mps = speed;
  p.undulation_amplitude_m = 0.0;
  p.segments = std::move(segments);
  return p;
}

TEST(SegmentTrajectory, BodyPitchFollowsTheAccelerationNoseDownWhenBraking) {
  // A slow brake (40 s) so the 0.3 s lag is negligible at its mid point: pitch = -gain * accel.
  const SimTrajectoryParams p = bodyOnly(
      {makeSegment("straight", 2.0), makeSegment("speed_change", 40.0, 0, 25, 0.0), makeSegment("stop", 2.0)}, 20.0);
  const SegmentTrajectory traj(p, 0);
  const double gain = p.body.pitch_gain_deg_per_mps2 * kPi / 180.0;
  const double tau_mid = 22.0;
  const double accel = traj.planarAt(tau_mid).accel;  // -1.875 * 20 / 40 = -0.9375 m/s^2
  ASSERT_LT(accel, -0.9);
  const Eigen::Vector2d angles = bodyAngles(traj, tau_mid);
  EXPECT_NEAR(angles.x(), -gain * accel, 2e-3 * gain);  // + = nose down (lag error ~ T^2 u'' ~ 1e-3)
  EXPECT_GT(angles.x(), 0.0);
  EXPECT_NEAR(angles.y(), 0.0, 1e-12);
  EXPECT_LT((traj.evaluateRelative(tau_mid).T_w_i.q * Eigen::Vector3d::UnitX()).z(), -0.5 * gain * 0.9);  // nose dips
  // Before the brake the body is level; when it stops the pitch decays with the time constant.
  EXPECT_NEAR(bodyAngles(traj, 1.0).x(), 0.0, 1e-12);
  // Against an independent solution of the lag: RK4 on pitch' = (-k a - pitch) / T at a fine step.
  double y = 0.0, max_err = 0.0;
  const double T = p.body.time_constant_s, h = 1e-3;
  auto f = [&](double t, double yy) { return (-gain * traj.planarAt(t).accel - yy) / T; };
  for (double t = 0.0; t < 43.0; t += h) {
    const double k1 = f(t, y), k2 = f(t + h / 2, y + h / 2 * k1), k3 = f(t + h / 2, y + h / 2 * k2),
                 k4 = f(t + h, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    max_err = std::max(max_err, std::abs(y - traj.bodyAttitudeAt(t + h).pitch));
  }
  EXPECT_LT(max_err, 1e-9);
  // A fast brake lags: the peak pitch comes after the peak deceleration and stays below gain * peak.
  const SegmentTrajectory fast(
      bodyOnly({makeSegment("speed_change", 1.0, 0, 25, 18.0), makeSegment("straight", 3.0)}, 20.0), 0);
  const double peak_decel = 1.875 * 2.0 / 1.0;  // at 0.5 s
  EXPECT_LT(fast.bodyAttitudeAt(0.5).pitch, 0.9 * gain * peak_decel);
  EXPECT_GT(fast.bodyAttitudeAt(0.7).pitch, fast.bodyAttitudeAt(0.5).pitch);
}

TEST(SegmentTrajectory, BodyRollsOutwardInATurnAndSquatsWhenAccelerating) {
  const double gain = SimBodyParams{}.roll_gain_deg_per_mps2 * kPi / 180.0;
  for (const double angle : {90.0, -90.0}) {
    const SegmentTrajectory traj(bodyOnly({makeSegment("turn", 0.0, angle, 25.0)}, 10.0), 0);
    const double tau = 0.5 * traj.durationSeconds();  // on the constant-rate arc, lag settled
    const double a_lat = 10.0 * 10.0 / 25.0 * (angle > 0 ? 1.0 : -1.0);
    const Eigen::Vector2d angles = bodyAngles(traj, tau);
    EXPECT_NEAR(angles.y(), gain * a_lat, 0.02 * gain * 4.0) << angle;
    // Left turn: the right side goes down, so the body's left axis points up (and the reverse).
    const double left_up = (traj.evaluateRelative(tau).T_w_i.q * Eigen::Vector3d::UnitY()).z();
    EXPECT_GT(angle > 0 ? left_up : -left_up, 0.5 * gain * 4.0) << angle;
  }
  const SegmentTrajectory go(bodyOnly({makeSegment("speed_change", 30.0, 0, 25, 20.0)}, 0.0), 0);
  EXPECT_LT(bodyAngles(go, 15.0).x(), 0.0);  // nose up when accelerating
}

TEST(SegmentTrajectory, HeaveStaysWithinItsBoundAndStandsStillWithTheCar) {
  const SimParams p = demoSimParams();
  const SegmentTrajectory traj = makeTrajectory(p);
  const double bound = p.trajectory.body.heave_amplitude_m;
  double max_heave = 0.0;
  for (double tau = 0.0; tau < traj.durationSeconds(); tau += 0.05) {
    const double heave = traj.evaluateRelative(tau).T_w_i.p.z() - traj.referenceRelative(tau).T_w_i.p.z();
    EXPECT_LE(std::abs(heave), bound + 1e-12);
    max_heave = std::max(max_heave, std::abs(heave));
  }
  EXPECT_GT(max_heave, 0.4 * bound);  // it moves, by centimetres
  // During the 5 s stop (33.9..38.9 s) the body does not move (heave is a function of the path).
  const TrajectoryState a = traj.evaluateRelative(34.5), b = traj.evaluateRelative(38.5);
  EXPECT_LT((a.T_w_i.p - b.T_w_i.p).norm(), 1e-12);
  EXPECT_LT(a.v_w.norm() + a.a_w.norm(), 1e-12);
  // Its own sub-stream: same seed same heave, another seed another.
  SimParams q = p;
  q.trajectory.seed = 99;
  const double h1 = makeTrajectory(p).heaveAt(123.0), h2 = makeTrajectory(p).heaveAt(123.0);
  EXPECT_EQ(h1, h2);
  EXPECT_NE(h1, makeTrajectory(q).heaveAt(123.0));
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
