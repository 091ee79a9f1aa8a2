// IMU synthesis: readings at rest and in a turn, noise statistics, timing, and
// a fine integration of the synthesised IMU that must reproduce the trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fcvio/geometry/so3.hpp"
#include "fcvio/sim/imu_synth.hpp"
#include "fcvio/sim/trajectory.hpp"
#include "sim_test_helpers.hpp"

namespace fcvio::sim {
namespace {

SimImuParams quietImu() {
  SimImuParams p;
  p.noise = false;
  return p;
}

TEST(ImuSynth, LevelImuAtRestReadsGravityUp) {
  SimTrajectoryParams tp;
  tp.initial_speed_mps = 0.0;
  tp.undulation_amplitude_m = 0.0;
  tp.initial_yaw_deg = 37.0;  // heading does not matter
  tp.segments = {makeSegment("stop", 2.0)};
  const SegmentTrajectory traj(tp, 0);
  const ImuSynthesis imu = synthesizeImu(traj, quietImu(), traj.startTime(), traj.endTime());
  ASSERT_EQ(imu.clean.size(), 201u);
  for (const ImuSample& s : imu.noisy) {
    EXPECT_LT((s.accel_i - Eigen::Vector3d(0.0, 0.0, 9.81)).norm(), 1e-12);
    EXPECT_LT(s.gyro_i.norm(), 1e-15);
  }
}

TEST(ImuSynth, ConstantRateTurnReadsTheYawRate) {
  const SimTrajectoryParams tp = fcvio::sim::test::quarterTurnAt10mps();
  const SegmentTrajectory traj(tp, 0);
  const ImuSynthesis imu = synthesizeImu(traj, quietImu(), traj.startTime(), traj.endTime());
  for (std::size_t k = 1; k + 1 < imu.clean.size(); ++k) {
    const ImuSample& s = imu.clean[k];
    EXPECT_NEAR(s.gyro_i.z(), 0.5, 1e-12);  // v / R
    EXPECT_NEAR(s.gyro_i.head<2>().norm(), 0.0, 1e-12);
    EXPECT_NEAR(s.accel_i.x(), 0.0, 1e-9);
    EXPECT_NEAR(s.accel_i.y(), 5.0, 1e-9);  // centripetal, toward the left (+y)
    EXPECT_NEAR(s.accel_i.z(), 9.81, 1e-9);
  }
}

TEST(ImuSynth, SamplesArePeriodicAndCoverTheInterval) {
  SimParams p = demoSimParams();
  p.t0_ns = 1317384506123456789;
  const SegmentTrajectory traj = makeTrajectory(p);
  SimImuParams ip;
  ip.rate_hz = 30.0;  // period 33333333 ns: does not divide the drive
  const ImuSynthesis imu = synthesizeImu(traj, ip, traj.startTime(), traj.endTime());
  EXPECT_EQ(imu.noisy.front().t_ns, p.t0_ns);
  for (std::size_t k = 1; k < imu.noisy.size(); ++k) {
    EXPECT_EQ(imu.noisy[k].t_ns - imu.noisy[k - 1].t_ns, 33333333);
    EXPECT_EQ(imu.noisy[k].t_ns, imu.clean[k].t_ns);
  }
  EXPECT_GE(imu.noisy.back().t_ns, traj.endTime());
  EXPECT_LT(imu.noisy[imu.noisy.size() - 2].t_ns, traj.endTime());
}

TEST(ImuSynth, WhiteNoiseHasTheConfiguredPerSampleSigma) {
  const SegmentTrajectory traj = makeTrajectory(demoSimParams());
  SimImuParams ip;  // defaults: 0.25 m/s^2, 0.26 deg/s per sample
  ip.accel_bias_mps2 = Eigen::Vector3d(0.1, -0.2, 0.3);
  const ImuSynthesis imu = synthesizeImu(traj, ip, traj.startTime(), traj.endTime());
  Eigen::Vector3d sum_a = Eigen::Vector3d::Zero(), sum2_a = sum_a, sum_g = sum_a, sum2_g = sum_a;
  for (std::size_t k = 0; k < imu.noisy.size(); ++k) {
    const Eigen::Vector3d da = imu.noisy[k].accel_i - imu.clean[k].accel_i - ip.accel_bias_mps2;
    const Eigen::Vector3d dg = imu.noisy[k].gyro_i - imu.clean[k].gyro_i;
    sum_a += da;
    sum2_a += da.cwiseAbs2();
    sum_g += dg;
    sum2_g += dg.cwiseAbs2();
    EXPECT_EQ(imu.accel_bias[k], ip.accel_bias_mps2);  // no walk by default
  }
  const double n = static_cast<double>(imu.noisy.size());
  const double gyro_sigma = 0.26 * std::numbers::pi / 180.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(sum2_a[i] / n), 0.25, 0.25 * 0.05);
    EXPECT_NEAR(sum_a[i] / n, 0.0, 0.02);
    EXPECT_NEAR(std::sqrt(sum2_g[i] / n), gyro_sigma, gyro_sigma * 0.05);
  }
}

TEST(ImuSynth, BiasWalkUsesItsOwnStream) {
  const SegmentTrajectory traj = makeTrajectory(demoSimParams());
  SimImuParams off, on;
  on.bias_walk = true;
  on.accel_bias_walk_density = 0.01;
  const ImuSynthesis a = synthesizeImu(traj, off, traj.startTime(), traj.endTime());
  const ImuSynthesis b = synthesizeImu(traj, on, traj.startTime(), traj.endTime());
  double sum2 = 0.0;
  for (std::size_t k = 1; k < b.noisy.size(); ++k) {
    // White noise identical; only the bias differs.
    const Eigen::Vector3d na = a.noisy[k].accel_i - a.accel_bias[k], nb = b.noisy[k].accel_i - b.accel_bias[k];
    EXPECT_LT((na - nb).norm(), 1e-12);
    sum2 += (b.accel_bias[k] - b.accel_bias[k - 1]).squaredNorm();
  }
  const double step_sigma = 0.01 * std::sqrt(0.01);  // density * sqrt(dt)
  EXPECT_NEAR(std::sqrt(sum2 / (3.0 * static_cast<double>(b.noisy.size() - 1))), step_sigma, 0.05 * step_sigma);
}

TEST(ImuSynth, FineIntegrationReproducesTheTrajectory) {
  const SegmentTrajectory traj = makeTrajectory(demoSimParams());
  SimImuParams ip = quietImu();
  ip.rate_hz = 1000.0;
  const ImuSynthesis imu = synthesizeImu(traj, ip, traj.startTime(), traj.endTime());
  const Eigen::Vector3d g_w(0.0, 0.0, -9.81);
  TrajectoryState x = traj.evaluate(imu.clean.front().t_ns);
  Eigen::Quaterniond q = x.T_w_i.q;
  Eigen::Vector3d p = x.T_w_i.p, v = x.v_w;
  double max_p = 0.0, max_v = 0.0, max_r = 0.0;
  for (std::size_t k = 0; k + 1 < imu.clean.size(); ++k) {
    const ImuSample& s0 = imu.clean[k];
    const ImuSample& s1 = imu.clean[k + 1];
    const double dt = nsToSeconds(s1.t_ns - s0.t_ns);
    // Second order: midpoint rotation, trapezoidal velocity, exact-for-linear-a position.
    const Eigen::Quaterniond q1 = (q * geometry::expQuat(0.5 * (s0.gyro_i + s1.gyro_i) * dt)).normalized();
    const Eigen::Vector3d a0 = q * s0.accel_i + g_w, a1 = q1 * s1.accel_i + g_w;
    p += v * dt + (2.0 * a0 + a1) / 6.0 * dt * dt;
    v += 0.5 * (a0 + a1) * dt;
    q = q1;
    const TrajectoryState g = traj.evaluate(s1.t_ns);
    max_p = std::max(max_p, (p - g.T_w_i.p).norm());
    max_v = std::max(max_v, (v - g.v_w).norm());
    max_r = std::max(max_r, test::angleBetween(q, g.T_w_i.q));
  }
  // 60 s of dead reckoning over the whole demo drive (500 m, turns, a stop).
  EXPECT_LT(max_p, 2e-4);
  EXPECT_LT(max_v, 2e-5);
  EXPECT_LT(max_r, 1e-6);
  RecordProperty("max_position_error_m", std::to_string(max_p));
  RecordProperty("max_velocity_error_mps", std::to_string(max_v));
  RecordProperty("max_rotation_error_rad", std::to_string(max_r * 1e6) + "e-6");
}

}  // namespace
}  // namespace fcvio::sim
