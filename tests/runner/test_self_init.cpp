// Self-initialisation (filter.init.mode self) on the simulator with fixed
// seeds: from rest and from motion; and proof that nothing in the filter's
// inputs depends on the ground truth (changed or missing ground truth, the
// same trajectory).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/runner/run.hpp"
#include "fcvio/sim/simulator.hpp"

namespace fcvio::runner {
namespace {

config::Config selfConfig(std::uint64_t seed) {
  config::Config c = config::defaultConfig();
  c.filter.init.mode = "self";
  applySeed(c, seed);
  return c;
}

/// Angle between the gravity directions of two IMU attitudes, deg.
double tiltErrorDeg(const Pose& est, const Pose& gt) {
  const Eigen::Vector3d a = est.q.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d b = gt.q.conjugate() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

// The demo drive starts at 8 m/s; the speed guess is 5 m/s (3 m/s off).
// Measured over seeds 1..3 (printed): tilt error at the start 0.2-0.5 deg
// (sigma 4.1 deg), velocity direction 0.3-0.5 deg, before the start was
// settled (filter.init.settle_s); settled, 1.0-1.4 deg (sigma 0.9-1.0: the
// filter's own tilt 4 s in, worse here than the accelerometer's at a steady
// speed) and 1.2-1.6 deg (the velocity keeps its body-frame direction). The
// speed comes from the road (the start's window and the road rows): speed
// error RMS 0.31-0.41 m/s, first-pose-aligned final drift 0.4-0.8 % (0.3-0.8 %
// unsettled). The bounds hold those numbers with a wide margin (without the
// road the speed is not reliably recovered: the accelerometer observes it
// only in the speed changes); docs/results/self-initialisation.md has the
// 10-run means.
TEST(SelfInit, FromMotionOnTheSimulator) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const RunResult r = runSimulated(selfConfig(seed));
    ASSERT_TRUE(r.self_init.has_value());
    EXPECT_EQ(r.self_init->kind, filter::StartKind::kMoving) << r.self_init->summary;
    const std::size_t k = static_cast<std::size_t>(r.first_filter_frame);
    EXPECT_EQ(k, 3u);  // 0.3 s at 10 Hz
    for (std::size_t i = 0; i < k; ++i) EXPECT_EQ(r.frames[i].report.kind, filter::UpdateKind::kInitialising);
    EXPECT_EQ(r.frames[k].report.kind, filter::UpdateKind::kInitialized);
    EXPECT_EQ(r.metrics.frames_initialising, 3);
    EXPECT_EQ(r.metrics.frames, static_cast<int>(r.frames.size()));  // no frame lost
    const FrameRecord& f = r.frames[k];
    const double tilt = tiltErrorDeg(f.T_w_i_est, f.T_w_i_gt);
    const double dir = angleDeg(f.v_w_est, f.v_w_gt);
    std::printf(
        "seed %llu: tilt %.3f deg (sigma %.2f), direction %.3f deg, speed err %.2f m/s, time to 0.3 m/s "
        "%.2f s, first-pose drift %.2f %%, speed RMS %.3f\n",
        static_cast<unsigned long long>(seed), tilt, r.self_init->sigma_tilt_rad * 180 / 3.14159265, dir,
        f.speed_err_mps, r.metrics.time_to_speed_err_0p3_s, r.metrics.first_pose_final_drift_pct,
        r.metrics.speed_err_rms_mps);
    EXPECT_TRUE(r.self_init->settled) << r.self_init->summary;
    EXPECT_LT(tilt, 2.0);
    EXPECT_LT(tilt, 3.0 * r.self_init->sigma_tilt_rad * 180 / 3.14159265);
    EXPECT_LT(dir, 2.0);
    // The speed from the road (the simulated front-end's road quota), not the
    // 5 m/s guess: 7.1-9.0 m/s against the true 8 m/s on these seeds.
    EXPECT_TRUE(r.self_init->speed_from_road) << r.self_init->summary;
    EXPECT_LT(std::abs(f.speed_err_mps), 3.0 * r.self_init->sigma_speed_mps);
    EXPECT_LT(std::abs(f.speed_err_mps), 1.5);
    EXPECT_LT(r.metrics.first_pose_final_drift_pct, 12.0);
    EXPECT_LT(r.metrics.speed_err_rms_mps, 3.0);
  }
}

/// A drive that speeds up from 8 to 9.5 m/s over its first second (0.8
/// m/s^2 over the start's 0.3 s window: about 5 deg of tilt in the mean
/// accelerometer), then a straight, a turn and a straight.
config::Config acceleratingStart(std::uint64_t seed, double settle_s) {
  config::Config c = selfConfig(seed);
  c.filter.init.settle_s = settle_s;
  c.sim.trajectory.initial_speed_mps = 8.0;
  c.sim.trajectory.segments = {sim::makeSegment("speed_change", 1.0, 0.0, 25.0, 9.5), sim::makeSegment("straight", 6.0),
                               sim::makeSegment("turn", 0.0, 90.0, 30.0), sim::makeSegment("straight", 10.0)};
  return c;
}

// Settling (filter.init.settle_s) takes the accelerating start's tilt from
// the filter 4 s later. Measured (seeds 1..3): 4.9 / 4.9 / 4.6 deg at the
// start unsettled, 1.75 / 0.29 / 1.14 deg settled (the filter's own tilt
// error 4 s in, sigma 0.9-1.0 deg); every frame is still reported, the
// start's the same frame.
TEST(SelfInit, SettlingTakesAnAcceleratingStartsTiltFromTheFilter) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const RunResult plain = runSimulated(acceleratingStart(seed, 0.0));
    const RunResult settled = runSimulated(acceleratingStart(seed, 4.0));
    ASSERT_TRUE(plain.self_init && settled.self_init);
    EXPECT_FALSE(plain.self_init->settled);
    EXPECT_TRUE(settled.self_init->settled) << settled.self_init->summary;
    ASSERT_EQ(plain.first_filter_frame, settled.first_filter_frame);
    EXPECT_EQ(plain.frames.size(), settled.frames.size());
    const std::size_t k = static_cast<std::size_t>(settled.first_filter_frame);
    const double tilt_plain = tiltErrorDeg(plain.frames[k].T_w_i_est, plain.frames[k].T_w_i_gt);
    const double tilt_settled = tiltErrorDeg(settled.frames[k].T_w_i_est, settled.frames[k].T_w_i_gt);
    std::printf("seed %llu: start tilt error %.2f deg unsettled, %.2f deg settled (sigma %.2f); drift %.2f / %.2f %%\n",
                static_cast<unsigned long long>(seed), tilt_plain, tilt_settled,
                settled.self_init->sigma_tilt_rad * 180 / 3.14159265, plain.metrics.first_pose_final_drift_pct,
                settled.metrics.first_pose_final_drift_pct);
    EXPECT_GT(tilt_plain, 3.0);
    EXPECT_LT(tilt_settled, 2.0);
    EXPECT_LT(tilt_settled, 0.5 * tilt_plain);
    EXPECT_LT(tilt_settled, 3.0 * settled.self_init->sigma_tilt_rad * 180 / 3.14159265);
  }
}

/// A drive that starts standing: 3 s stop, then away to 8 m/s, a turn, a straight.
config::Config restStart(std::uint64_t seed) {
  config::Config c = selfConfig(seed);
  c.sim.trajectory.initial_speed_mps = 0.0;
  c.sim.trajectory.segments = {sim::makeSegment("stop", 3.0), sim::makeSegment("speed_change", 5.0, 0.0, 25.0, 8.0),
                               sim::makeSegment("turn", 0.0, 90.0, 30.0), sim::makeSegment("straight", 10.0)};
  return c;
}

// From rest: roll/pitch from the mean accelerometer (0.25 m/s^2 noise per
// sample, 30 samples: about 0.3 deg), the gyro bias from the mean gyroscope,
// zero velocity. The speed error is below 0.3 m/s from the first frame on
// through the stop and the first second of the drive-away (the first 4 s);
// later excursions (up to 0.6 m/s while speeding up) are the filter's, as
// from the true start: the self-initialised speed error RMS
// stays within 0.1 m/s of the ground-truth-initialised run's (measured: within
// 0.02 m/s; RMS 0.07-0.37 m/s over seeds 1..3).
TEST(SelfInit, FromRestOnTheSimulator) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    config::Config c = restStart(seed);
    c.sim.imu.gyro_bias_radps = Eigen::Vector3d(0.002, -0.003, 0.004);
    c.filter.init.settle_s = 4.0;  // a moving start's only: a rest start is not settled
    const RunResult r = runSimulated(c);
    ASSERT_TRUE(r.self_init.has_value());
    EXPECT_EQ(r.self_init->kind, filter::StartKind::kRest) << r.self_init->summary;
    EXPECT_FALSE(r.self_init->settled) << r.self_init->summary;
    const FrameRecord& f = r.frames[static_cast<std::size_t>(r.first_filter_frame)];
    const double tilt = tiltErrorDeg(f.T_w_i_est, f.T_w_i_gt);
    const double bg_err = (r.self_init->state.bg - c.sim.imu.gyro_bias_radps).norm();
    std::printf(
        "seed %llu: tilt %.3f deg (sigma %.3f), gyro bias error %.5f rad/s (sigma %.5f), time to 0.3 m/s "
        "%.2f s, speed RMS %.3f, first-pose drift %.2f %%\n",
        static_cast<unsigned long long>(seed), tilt, r.self_init->sigma_tilt_rad * 180 / 3.14159265, bg_err,
        r.self_init->sigma_gyro_bias_radps, r.metrics.time_to_speed_err_0p3_s, r.metrics.speed_err_rms_mps,
        r.metrics.first_pose_final_drift_pct);
    EXPECT_LT(tilt, 0.6);
    EXPECT_LT(tilt, 3.0 * r.self_init->sigma_tilt_rad * 180 / 3.14159265);
    EXPECT_LT(bg_err, 0.003);  // 0.26 deg/s noise per sample, 30 samples
    EXPECT_LT(bg_err, 3.0 * std::sqrt(3.0) * r.self_init->sigma_gyro_bias_radps);
    EXPECT_EQ(f.v_w_est.norm(), 0.0);
    for (const FrameRecord& g : r.frames) {
      if (nsToSeconds(g.t_ns - r.frames.front().t_ns) <= 4.0) { EXPECT_LT(std::abs(g.speed_err_mps), 0.3); }
    }
    config::Config from_truth = c;
    from_truth.filter.init.mode = "groundtruth";
    const RunResult t = runSimulated(from_truth);
    std::printf("  from the true start: speed RMS %.3f, final drift %.2f %%\n", t.metrics.speed_err_rms_mps,
                t.metrics.final_drift_pct);
    EXPECT_LT(r.metrics.speed_err_rms_mps, t.metrics.speed_err_rms_mps + 0.1);
  }
}

/// Relative motion between consecutive estimated IMU poses.
std::vector<Pose> relativeMotion(const RunResult& r) {
  std::vector<Pose> out;
  for (std::size_t k = 1; k < r.frames.size(); ++k) {
    out.push_back(r.frames[k - 1].T_w_i_est.inverse() * r.frames[k].T_w_i_est);
  }
  return out;
}

void expectSameRelativeTrajectory(const RunResult& a, const RunResult& b) {
  const std::vector<Pose> ra = relativeMotion(a), rb = relativeMotion(b);
  ASSERT_EQ(ra.size(), rb.size());
  double worst = 0;
  for (std::size_t k = 0; k < ra.size(); ++k) {
    worst = std::max({worst, (ra[k].p - rb[k].p).norm(), ra[k].q.angularDistance(rb[k].q)});
  }
  EXPECT_LT(worst, 1e-9);
}

// Nothing the filter reads depends on the ground truth: moved, rotated and
// re-speeded ground truth, or none at all, give the same relative trajectory.
// With --init groundtruth it does differ (the test could fail).
TEST(SelfInit, ChangedOrMissingGroundTruthGivesTheSameRelativeTrajectory) {
  config::Config c = selfConfig(4);
  c.sim.trajectory.segments.resize(3);
  const filter::Rig rig = c.camera.toRig();
  const sim::SimulatedDataset data = sim::simulate(c.sim, rig.camera, rig.T_i_c);
  const std::vector<ImuState> truth = simulatedFrameTruth(data);
  std::vector<ImuState> changed = truth;
  const Pose shift{Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.1, 0.2, 1).normalized())),
                   Eigen::Vector3d(100, -50, 3)};
  for (ImuState& s : changed) {
    s.T_w_i = shift * s.T_w_i;
    s.v_w = 1.7 * (shift.q * s.v_w);
    s.ba = Eigen::Vector3d(0.3, 0.2, 0.1);
    s.bg = Eigen::Vector3d(0.01, 0.02, 0.03);
  }
  const auto run = [&](const config::Config& cfg, const std::vector<ImuState>& t) {
    RunResult r;
    r.config = cfg;
    runFilterOverFrames(rig, data.frames, data.imu, t, {}, r);
    return r;
  };
  const RunResult a = run(c, truth), b = run(c, changed), none = run(c, {});
  expectSameRelativeTrajectory(a, b);
  expectSameRelativeTrajectory(a, none);
  EXPECT_FALSE(none.has_ground_truth);
  EXPECT_TRUE(std::isnan(none.metrics.ate_rmse_m));
  EXPECT_TRUE(std::isnan(none.frames.back().speed_err_mps));
  EXPECT_NEAR(none.metrics.estimate_path_length_m, a.metrics.estimate_path_length_m, 1e-6);

  config::Config gt = c;
  gt.filter.init.mode = "groundtruth";
  const RunResult ga = run(gt, truth), gb = run(gt, changed);
  EXPECT_GT((relativeMotion(ga).back().p - relativeMotion(gb).back().p).norm(), 1e-3);
  EXPECT_THROW(run(gt, {}), Error);  // groundtruth mode needs it
}

TEST(SelfInit, UnknownModeAndTooShortRunsAreClearErrors) {
  config::Config c = selfConfig(1);
  c.filter.init.mode = "oracle";
  EXPECT_THROW(runSimulated(c), Error);
  EXPECT_THROW(config::parseConfig("filter:\n  init:\n    mode: oracle\n", "test"), Error);
}

}  // namespace
}  // namespace fcvio::runner
