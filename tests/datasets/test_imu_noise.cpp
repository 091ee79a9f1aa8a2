// IMU noise injection: statistics, determinism, bias, disabled, parameters.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "fcvio/core/error.hpp"
#include "fcvio/datasets/imu_noise.hpp"

namespace fcvio::datasets {
namespace {

std::vector<ImuSample> restingImu(std::size_t n) {
  std::vector<ImuSample> imu(n);
  for (std::size_t k = 0; k < n; ++k) {
    imu[k].t_ns = static_cast<TimestampNs>(k) * 5'000'000;
    imu[k].accel_i = Eigen::Vector3d(0.1, -0.2, 9.81);
    imu[k].gyro_i = Eigen::Vector3d(0.01, 0.02, -0.03);
  }
  return imu;
}

struct Stats {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d std = Eigen::Vector3d::Zero();
};

/// Per-axis mean and std of (noisy - clean) for accel (gyro = false) or gyro.
Stats residualStats(const std::vector<ImuSample>& noisy, const std::vector<ImuSample>& clean, bool gyro) {
  Stats s;
  const double n = static_cast<double>(noisy.size());
  for (std::size_t k = 0; k < noisy.size(); ++k) {
    const Eigen::Vector3d d = gyro ? Eigen::Vector3d(noisy[k].gyro_i - clean[k].gyro_i)
                                   : Eigen::Vector3d(noisy[k].accel_i - clean[k].accel_i);
    s.mean += d / n;
  }
  for (std::size_t k = 0; k < noisy.size(); ++k) {
    const Eigen::Vector3d d = gyro ? Eigen::Vector3d(noisy[k].gyro_i - clean[k].gyro_i)
                                   : Eigen::Vector3d(noisy[k].accel_i - clean[k].accel_i);
    s.std += (d - s.mean).cwiseAbs2() / (n - 1.0);
  }
  s.std = s.std.cwiseSqrt();
  return s;
}

TEST(ImuNoise, DefaultsAreThePapers) {
  const ImuNoiseInjection p;
  EXPECT_EQ(p.accel_sigma_mps2, 0.25);
  EXPECT_EQ(p.gyro_sigma_dps, 0.26);
  EXPECT_TRUE(p.accel_bias_mps2.isZero());
  EXPECT_TRUE(p.gyro_bias_radps.isZero());
  EXPECT_TRUE(p.enabled);
}

TEST(ImuNoise, SampleStdWithinFivePercentAndZeroMean) {
  const std::vector<ImuSample> clean = restingImu(100'000);
  const ImuNoiseInjection p;
  const std::vector<ImuSample> noisy = injectImuNoise(clean, p);
  ASSERT_EQ(noisy.size(), clean.size());
  const double gyro_sigma = p.gyro_sigma_dps * std::numbers::pi / 180.0;
  const Stats a = residualStats(noisy, clean, false);
  const Stats g = residualStats(noisy, clean, true);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(a.std[j], p.accel_sigma_mps2, 0.05 * p.accel_sigma_mps2) << "accel axis " << j;
    EXPECT_NEAR(g.std[j], gyro_sigma, 0.05 * gyro_sigma) << "gyro axis " << j;
    // Standard error of the mean is sigma / sqrt(1e5) = 0.0032 sigma; allow 5 of them.
    EXPECT_NEAR(a.mean[j], 0.0, 0.016 * p.accel_sigma_mps2) << "accel axis " << j;
    EXPECT_NEAR(g.mean[j], 0.0, 0.016 * gyro_sigma) << "gyro axis " << j;
  }
  for (std::size_t k = 0; k < clean.size(); ++k) ASSERT_EQ(noisy[k].t_ns, clean[k].t_ns);
}

TEST(ImuNoise, AxesAndSensorsAreUncorrelated) {
  const std::vector<ImuSample> clean = restingImu(100'000);
  const std::vector<ImuSample> noisy = injectImuNoise(clean, ImuNoiseInjection{});
  double axy = 0.0, ag = 0.0, lag = 0.0, aa = 0.0;
  for (std::size_t k = 1; k < clean.size(); ++k) {
    const Eigen::Vector3d da = noisy[k].accel_i - clean[k].accel_i;
    const Eigen::Vector3d dg = noisy[k].gyro_i - clean[k].gyro_i;
    const Eigen::Vector3d da_prev = noisy[k - 1].accel_i - clean[k - 1].accel_i;
    axy += da.x() * da.y();
    ag += da.x() * dg.x();
    lag += da.x() * da_prev.x();
    aa += da.x() * da.x();
  }
  // Correlation coefficients; 1/sqrt(1e5) = 0.003, allow about 5 of them.
  const double dg_scale = 0.26 * std::numbers::pi / 180.0 / 0.25;
  EXPECT_LT(std::abs(axy / aa), 0.015);
  EXPECT_LT(std::abs(ag / aa / dg_scale), 0.015);
  EXPECT_LT(std::abs(lag / aa), 0.015);
}

TEST(ImuNoise, SameSeedIdenticalDifferentSeedDifferent) {
  const std::vector<ImuSample> clean = restingImu(1000);
  ImuNoiseInjection p;
  const std::vector<ImuSample> a = injectImuNoise(clean, p);
  const std::vector<ImuSample> b = injectImuNoise(clean, p);
  p.seed = 2;
  const std::vector<ImuSample> c = injectImuNoise(clean, p);
  std::size_t same_as_other_seed = 0;
  for (std::size_t k = 0; k < clean.size(); ++k) {
    ASSERT_EQ(a[k].accel_i, b[k].accel_i) << k;  // bit-identical
    ASSERT_EQ(a[k].gyro_i, b[k].gyro_i) << k;
    if (a[k].accel_i == c[k].accel_i || a[k].gyro_i == c[k].gyro_i) ++same_as_other_seed;
  }
  EXPECT_EQ(same_as_other_seed, 0u);
}

TEST(ImuNoise, StreamsAreSeparatePerSensor) {
  // Changing the accelerometer sigma must not change the gyroscope draws.
  const std::vector<ImuSample> clean = restingImu(500);
  ImuNoiseInjection p;
  const std::vector<ImuSample> a = injectImuNoise(clean, p);
  p.accel_sigma_mps2 = 0.0;
  const std::vector<ImuSample> b = injectImuNoise(clean, p);
  for (std::size_t k = 0; k < clean.size(); ++k) {
    ASSERT_EQ(a[k].gyro_i, b[k].gyro_i) << k;
    ASSERT_EQ(b[k].accel_i, clean[k].accel_i) << k;
  }
}

TEST(ImuNoise, DisabledIsIdentity) {
  const std::vector<ImuSample> clean = restingImu(100);
  ImuNoiseInjection p;
  p.enabled = false;
  p.accel_bias_mps2 = Eigen::Vector3d(1, 2, 3);
  p.gyro_bias_radps = Eigen::Vector3d(0.1, 0.2, 0.3);
  const std::vector<ImuSample> out = injectImuNoise(clean, p);
  ASSERT_EQ(out.size(), clean.size());
  for (std::size_t k = 0; k < clean.size(); ++k) {
    EXPECT_EQ(out[k].t_ns, clean[k].t_ns);
    EXPECT_EQ(out[k].accel_i, clean[k].accel_i);
    EXPECT_EQ(out[k].gyro_i, clean[k].gyro_i);
  }
  EXPECT_TRUE(injectImuNoise({}, ImuNoiseInjection{}).empty());
}

TEST(ImuNoise, BiasIsAddedExactlyWithoutNoise) {
  const std::vector<ImuSample> clean = restingImu(100);
  ImuNoiseInjection p;
  p.accel_sigma_mps2 = 0.0;
  p.gyro_sigma_dps = 0.0;
  p.accel_bias_mps2 = Eigen::Vector3d(0.1, -0.2, 0.3);
  p.gyro_bias_radps = Eigen::Vector3d(0.01, 0.02, -0.005);
  const std::vector<ImuSample> out = injectImuNoise(clean, p);
  for (std::size_t k = 0; k < clean.size(); ++k) {
    EXPECT_TRUE((out[k].accel_i - clean[k].accel_i - p.accel_bias_mps2).isZero(1e-12));
    EXPECT_TRUE((out[k].gyro_i - clean[k].gyro_i - p.gyro_bias_radps).isZero(1e-12));
  }
}

TEST(ImuNoise, BiasShiftsTheMeanWithNoise) {
  const std::vector<ImuSample> clean = restingImu(100'000);
  ImuNoiseInjection p;
  p.accel_bias_mps2 = Eigen::Vector3d(0.1, -0.2, 0.3);
  p.gyro_bias_radps = Eigen::Vector3d(0.01, 0.02, -0.005);
  const std::vector<ImuSample> out = injectImuNoise(clean, p);
  const Stats a = residualStats(out, clean, false);
  const Stats g = residualStats(out, clean, true);
  EXPECT_TRUE((a.mean - p.accel_bias_mps2).isZero(0.005)) << a.mean.transpose();
  EXPECT_TRUE((g.mean - p.gyro_bias_radps).isZero(0.0001)) << g.mean.transpose();
}

TEST(ImuNoise, RejectsBadParameters) {
  const std::vector<ImuSample> clean = restingImu(10);
  ImuNoiseInjection p;
  p.accel_sigma_mps2 = -1.0;
  EXPECT_THROW(injectImuNoise(clean, p), Error);
  p = ImuNoiseInjection{};
  p.gyro_sigma_dps = std::nan("");
  EXPECT_THROW(injectImuNoise(clean, p), Error);
  p = ImuNoiseInjection{};
  p.gyro_bias_radps.x() = INFINITY;
  EXPECT_THROW(injectImuNoise(clean, p), Error);
}

/// Collects the keys that describe() names, with their ranges.
struct KeyCollector {
  std::vector<std::string> keys;
  int ranged = 0;
  void field(const std::string& k, double& v, double lo, double hi, const std::string& doc) {
    keys.push_back(k);
    EXPECT_GE(v, lo);
    EXPECT_LE(v, hi);
    EXPECT_FALSE(doc.empty());
    ++ranged;
  }
  template <class T>
  void field(const std::string& k, T&, const std::string& doc) {
    keys.push_back(k);
    EXPECT_FALSE(doc.empty());
  }
};

TEST(ImuNoise, DescribeNamesEveryField) {
  ImuNoiseInjection p;
  KeyCollector c;
  describe(c, p);
  const std::vector<std::string> expected = {"accel_sigma_mps2", "gyro_sigma_dps", "accel_bias_mps2",
                                             "gyro_bias_radps",  "seed",           "enabled"};
  EXPECT_EQ(c.keys, expected);
  EXPECT_EQ(c.ranged, 2);
  // Reminder to update describe() when a field is added.
  EXPECT_EQ(sizeof(ImuNoiseInjection), 2 * sizeof(double) + 2 * sizeof(Eigen::Vector3d) + 16);
}

}  // namespace
}  // namespace fcvio::datasets
