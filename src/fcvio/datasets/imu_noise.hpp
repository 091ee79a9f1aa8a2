#pragma once
// White noise (and a constant bias) added to a RECORDED IMU stream, as the
// paper does for its dataset experiments: per-sample standard deviations, not
// the continuous densities the filter assumes (imu/imu_params.hpp). The two
// are separate on purpose: the filter is told its own noise model in
// filter.imu, this only corrupts the input.
//
// Deterministic: a seed gives the same output on every run. Two independent
// streams (std::mt19937_64), one for the accelerometer and one for the
// gyroscope, so changing one sigma leaves the other's draws unchanged. The
// Gaussian is a Box-Muller transform on 53-bit uniforms, not
// std::normal_distribution, so the output does not depend on the standard
// library (only on std::log / std::sqrt / std::cos / std::sin of the libm).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "fcvio/core/types.hpp"

namespace fcvio::datasets {

struct ImuNoiseInjection {
  double accel_sigma_mps2 = 0.25;                             ///< white accelerometer noise per sample, m/s^2 (std dev)
  double gyro_sigma_dps = 0.26;                               ///< white gyroscope noise per sample, deg/s (std dev)
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();  ///< constant bias added, m/s^2, IMU frame
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();  ///< constant bias added, rad/s, IMU frame
  std::uint64_t seed = 1;                                     ///< random seed; same seed, same noise
  bool enabled = true;  ///< false: the recording is used as it is (no noise, no bias)
};

/// Returns `imu` with, per sample k and axis j,
///   accel[j] += accel_bias[j] + accel_sigma * n_a(k, j)
///   gyro[j]  += gyro_bias[j]  + gyro_sigma_dps * pi / 180 * n_g(k, j),
/// n ~ N(0, 1) independent. Timestamps are unchanged. A copy when disabled.
/// Throws fcvio::Error for negative or non-finite parameters.
std::vector<ImuSample> injectImuNoise(const std::vector<ImuSample>& imu, const ImuNoiseInjection& p);

/// Field descriptions for the config visitors (io/config_visitors.hpp).
template <class V>
void describe(V& v, ImuNoiseInjection& p) {
  v.field("accel_sigma_mps2", p.accel_sigma_mps2, 0.0, 100.0,
          "white accelerometer noise added to each recorded sample, std dev in m/s^2");
  v.field("gyro_sigma_dps", p.gyro_sigma_dps, 0.0, 100.0,
          "white gyroscope noise added to each recorded sample, std dev in deg/s");
  v.field("accel_bias_mps2", p.accel_bias_mps2, "constant accelerometer bias added, m/s^2 (IMU frame)");
  v.field("gyro_bias_radps", p.gyro_bias_radps, "constant gyroscope bias added, rad/s (IMU frame)");
  v.field("seed", p.seed, "random seed of the injected noise (same seed, same noise)");
  v.field("enabled", p.enabled, "false: use the recorded IMU unchanged");
}

}  // namespace fcvio::datasets
