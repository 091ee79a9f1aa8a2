#pragma once
// IMU noise model used by the FILTER (what it believes). The simulator and the
// dataset noise injection have their own, separate parameters.

#include <Eigen/Core>

namespace fcvio::imu {

struct ImuNoiseParams {
  double accel_noise_density = 0.025;    ///< white accel noise, m/s^2/sqrt(Hz) (0.25 m/s^2 per sample at 100 Hz)
  double gyro_noise_density = 4.538e-4;  ///< white gyro noise, rad/s/sqrt(Hz) (0.26 deg/s per sample at 100 Hz)
  double accel_bias_random_walk = 1e-3;  ///< accel bias walk, m/s^3/sqrt(Hz)
  double gyro_bias_random_walk = 1e-5;   ///< gyro bias walk, rad/s^2/sqrt(Hz)
  double gravity_mps2 = 9.81;            ///< magnitude of gravity; g_w = (0, 0, -gravity)
  bool zero_order_hold =
      false;  ///< true: each sample holds until the next (the paper); false: linear interpolation between samples
};

}  // namespace fcvio::imu
