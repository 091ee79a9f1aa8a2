#pragma once
// IMU synthesis from a trajectory: exact specific force and angular rate at
// each sample time, plus optional white noise, constant biases and bias walk.

#include <Eigen/Core>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/sim/sim_params.hpp"
#include "fcvio/sim/trajectory.hpp"

namespace fcvio::sim {

/// Ideal IMU reading of a state: f_i = R_w_i^T (a_w - g_w), gyro_i = omega_i,
/// with g_w = (0, 0, -gravity). A level IMU at rest reads (0, 0, +gravity).
ImuSample idealImu(const TrajectoryState& state, double gravity_mps2, TimestampNs t_ns = 0);

struct ImuSynthesis {
  std::vector<ImuSample> clean;             ///< without noise and bias
  std::vector<ImuSample> noisy;             ///< measured: clean + bias + white noise
  std::vector<Eigen::Vector3d> accel_bias;  ///< true accel bias at each sample, m/s^2
  std::vector<Eigen::Vector3d> gyro_bias;   ///< true gyro bias at each sample, rad/s
};

/// Samples at t0 + k * dt (dt = round(1e9 / rate) ns), k = 0.. until the first
/// sample at or after t_end, so [t0, t_end] is covered. Noise uses its own
/// stream (params.seed) and the bias walk another (params.bias_seed): switching
/// the walk on or off does not change the white noise. The bias at sample k is
/// the one the measurement k contains; it walks by sigma_w sqrt(dt) N(0, 1)
/// between samples.
ImuSynthesis synthesizeImu(const Trajectory& trajectory, const SimImuParams& params, TimestampNs t0_ns,
                           TimestampNs t_end_ns);

/// Sample period in ns for a rate in Hz (rounded to the nearest ns).
TimestampNs periodNs(double rate_hz);

}  // namespace fcvio::sim
