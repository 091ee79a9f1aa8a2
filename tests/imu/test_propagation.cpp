#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "fcvio/geometry/so3.hpp"
#include "fcvio/imu/propagation.hpp"

using namespace fcvio;
using namespace fcvio::imu;

namespace {

/// Planar drive with constant yaw rate w and constant forward acceleration a:
/// closed-form pose, velocity and IMU readings (x forward, z up).
struct AnalyticTurn {
  double s0 = 8.0, a = 0.6, w = 0.15, g = 9.81;
  double speed(double t) const { return s0 + a * t; }
  KinematicState state(double t) const {
    const double c = std::cos(w * t), s = std::sin(w * t), v = speed(t);
    KinematicState k;
    k.p_w = {v * s / w + a * (c - 1.0) / (w * w), -v * c / w + a * s / (w * w) + s0 / w, 1.5};
    k.v_w = {v * c, v * s, 0.0};
    k.q_w_i = geometry::expQuat(Eigen::Vector3d(0, 0, w * t));
    return k;
  }
  ImuSample imu(double t) const {
    return {secondsToNs(t), Eigen::Vector3d(a, speed(t) * w, g), Eigen::Vector3d(0, 0, w)};
  }
};

struct Errors {
  double position = 0, velocity = 0, attitude = 0;
};

Errors propagateAnalytic(const AnalyticTurn& traj, double rate_hz, double duration_s, bool hold) {
  const int n = static_cast<int>(std::lround(duration_s * rate_hz));
  std::vector<ImuSample> samples;
  for (int i = 1; i <= n; ++i) samples.push_back(traj.imu(i / rate_hz));
  const Eigen::Vector3d g_w(0, 0, -traj.g);
  const KinematicState end = propagate(traj.state(0.0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), traj.imu(0.0),
                                       samples, 0, secondsToNs(duration_s), g_w, hold);
  const KinematicState truth = traj.state(duration_s);
  return {(end.p_w - truth.p_w).norm(), (end.v_w - truth.v_w).norm(), end.q_w_i.angularDistance(truth.q_w_i)};
}

}  // namespace

namespace {

/// Propagates the analytic turn over 10 s at `rate_hz`, prints the errors and
/// checks them against the bounds (position m, velocity m/s, attitude rad).
Errors expectAnalyticWithin(double rate_hz, bool zero_order_hold, double max_position, double max_velocity,
                            double max_attitude) {
  const Errors e = propagateAnalytic(AnalyticTurn{}, rate_hz, 10.0, zero_order_hold);
  std::printf("%g Hz %s: position %.4g m, velocity %.4g m/s, attitude %.3g rad\n", rate_hz,
              zero_order_hold ? "zero-order hold" : "linear", e.position, e.velocity, e.attitude);
  EXPECT_LT(e.position, max_position);
  EXPECT_LT(e.velocity, max_velocity);
  EXPECT_LT(e.attitude, max_attitude);
  return e;
}

}  // namespace

TEST(Propagation, ReproducesAnalyticTrajectoryAt100Hz) {
  // Over 10 s (about 110 m, 86 deg of turn), linear interpolation between
  // samples (the default). Measured: 1.9e-5 m, 2.0e-6 m/s.
  expectAnalyticWithin(100.0, false, 1e-4, 1e-5, 1e-9);
  // Zero-order hold (the paper). Measured: 0.021 m, 0.0041 m/s, 1e-14 rad:
  // the hold of a reading that ramps within each interval.
  expectAnalyticWithin(100.0, true, 0.03, 0.006, 1e-9);
}

TEST(Propagation, ReproducesAnalyticTrajectoryAt10Hz) {
  // Zero-order hold of 10 Hz samples (KITTI synced OXTS) is first order in dt
  // because the readings change within each interval: measured 0.21 m, 0.041 m/s.
  expectAnalyticWithin(10.0, false, 1e-2, 1e-3, 1e-9);
  const Errors e = expectAnalyticWithin(10.0, true, 0.3, 0.06, 1e-9);
  // And the error shrinks ~10x from 10 Hz to 100 Hz (first-order convergence).
  const Errors fine = propagateAnalytic(AnalyticTurn{}, 100.0, 10.0, true);
  EXPECT_GT(e.position / fine.position, 7.0);
}

TEST(Propagation, ConstantInputsAtRestAndStraight) {
  // At rest, level: the accelerometer reads +g and nothing moves.
  KinematicState s;
  s.p_w = {1, 2, 3};
  const ImuSample rest{0, {0, 0, 9.81}, {0, 0, 0}};
  const KinematicState r =
      propagate(s, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), rest, {}, 0, secondsToNs(5.0), {0, 0, -9.81});
  EXPECT_LT((r.p_w - s.p_w).norm(), 1e-12);
  EXPECT_LT(r.v_w.norm(), 1e-12);
  // Biases are subtracted: a reading of g + ba with bias ba also stays still.
  const Eigen::Vector3d ba(0.1, -0.2, 0.05), bg(0.01, 0.0, -0.02);
  const ImuSample biased{0, Eigen::Vector3d(0, 0, 9.81) + ba, bg};
  const KinematicState b = propagate(s, ba, bg, biased, {}, 0, secondsToNs(5.0), {0, 0, -9.81});
  EXPECT_LT((b.p_w - s.p_w).norm(), 1e-12);
  EXPECT_LT(b.q_w_i.angularDistance(s.q_w_i), 1e-12);
}

TEST(Propagation, SegmentsCoverTheIntervalWithHeldSample) {
  // Jittered samples, one exactly at the start, one past the end.
  const ImuSample held{-5'000'000, {1, 0, 0}, {0, 0, 0}};
  std::vector<ImuSample> s{{0, {2, 0, 0}, {}}, {31'000'000, {3, 0, 0}, {}}, {100'000'000, {4, 0, 0}, {}}};
  double total = 0.0, weighted = 0.0;
  int calls = 0;
  forEachSegment(held, s, 0, 100'000'000, true, [&](const ImuSample& m, double dt) {
    total += dt;
    weighted += m.accel_i.x() * dt;
    ++calls;
  });
  EXPECT_NEAR(total, 0.1, 1e-15);
  EXPECT_NEAR(weighted, 2 * 0.031 + 3 * 0.069, 1e-12);  // the sample at t_a replaces `held`
  EXPECT_EQ(calls, 2);
  // No samples at all: the held sample drives the whole interval.
  calls = 0;
  forEachSegment(held, {}, 0, 50'000'000, false, [&](const ImuSample& m, double dt) {
    EXPECT_EQ(m.accel_i.x(), 1.0);
    EXPECT_NEAR(dt, 0.05, 1e-15);
    ++calls;
  });
  EXPECT_EQ(calls, 1);
  // Linear interpolation: the mean of the end readings of each segment; the
  // held sample at -5 ms is interpolated towards the sample at 0.
  total = weighted = 0.0;
  forEachSegment(held, s, 0, 100'000'000, false, [&](const ImuSample& m, double dt) {
    total += dt;
    weighted += m.accel_i.x() * dt;
  });
  EXPECT_NEAR(total, 0.1, 1e-15);
  EXPECT_NEAR(weighted, 2.5 * 0.031 + 3.5 * 0.069, 1e-12);
}

TEST(Propagation, ProcessNoiseMatchesMonteCarlo) {
  // Push white accel/gyro noise (per-sample std density / sqrt(dt)) through the
  // exact nonlinear propagation and compare the spread with processNoise().
  const AnalyticTurn traj;
  ImuNoiseParams noise;
  noise.accel_noise_density = 0.05;
  noise.gyro_noise_density = 0.002;
  noise.accel_bias_random_walk = 0.0;
  noise.gyro_bias_random_walk = 0.0;
  const double rate = 100.0, duration = 1.0;
  const int n = static_cast<int>(duration * rate);
  std::vector<ImuSample> clean;
  for (int i = 1; i <= n; ++i) clean.push_back(traj.imu(i / rate));
  const KinematicState s0 = traj.state(0.0);
  const Eigen::Vector3d g_w(0, 0, -traj.g), z3 = Eigen::Vector3d::Zero();
  const KinematicState mean = propagate(s0, z3, z3, traj.imu(0.0), clean, 0, secondsToNs(duration), g_w);
  const Matrix15d Q = processNoise(s0, z3, z3, traj.imu(0.0), clean, 0, secondsToNs(duration), noise);

  std::mt19937_64 rng(123);
  std::normal_distribution<double> nd(0.0, 1.0);
  const double sa = noise.accel_noise_density * std::sqrt(rate);
  const double sg = noise.gyro_noise_density * std::sqrt(rate);
  const int runs = 4000;
  Eigen::Matrix<double, 9, 9> C = Eigen::Matrix<double, 9, 9>::Zero();
  for (int r = 0; r < runs; ++r) {
    auto noisy = [&](ImuSample m) {
      m.accel_i += sa * Eigen::Vector3d(nd(rng), nd(rng), nd(rng));
      m.gyro_i += sg * Eigen::Vector3d(nd(rng), nd(rng), nd(rng));
      return m;
    };
    std::vector<ImuSample> samples;
    for (const auto& m : clean) samples.push_back(noisy(m));
    const KinematicState k = propagate(s0, z3, z3, noisy(traj.imu(0.0)), samples, 0, secondsToNs(duration), g_w);
    Eigen::Matrix<double, 9, 1> d;
    d << k.p_w - mean.p_w, k.v_w - mean.v_w, geometry::boxminus(k.q_w_i, mean.q_w_i);
    C += d * d.transpose() / runs;
  }
  for (int i = 0; i < 9; ++i) { EXPECT_NEAR(C(i, i) / Q(i, i), 1.0, 0.12) << "diagonal " << i; }
  // The attitude-velocity coupling through gravity (a roll error tilts g into
  // lateral velocity, a pitch error into forward velocity) has the right sign
  // and size.
  EXPECT_NEAR(C(4, 6) / Q(4, 6), 1.0, 0.15);
  EXPECT_NEAR(C(3, 7) / Q(3, 7), 1.0, 0.15);
}
