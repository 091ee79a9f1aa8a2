#pragma once
// How far a recording's attitude output runs from its own gyroscope.
//
// A GPS/INS unit's attitude is the output of its navigation filter; its rates
// are the gyroscope's. On KITTI the OXTS RT3003's attitude steps match the
// integral of its rates best when the rates are taken about 56 ms later: its
// attitude at t is what its gyroscope reaches at t + 56 ms (lag_s = -0.056;
// 2011_09_30_drive_0033: 0.095 deg RMS a 0.1 s step unshifted, 0.047 deg
// shifted). Its velocities agree with its accelerations unshifted
// (docs/results/rotation.md). Semi-synthetic features seen from the recorded
// attitudes then turn 56 ms before the gyroscope says, a disagreement no real
// camera has, which the filter can only split between heading and gyroscope
// bias; the runner moves the attitudes onto the gyroscope's time with the lag
// estimated here (semi_synthetic.estimate_attitude_lag).

#include <span>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"

namespace fcvio::sim {

struct AttitudeLagFit {
  bool valid = false;
  double lag_s = 0.0;                   ///< recorded attitude(t) = the gyroscope's attitude at t - lag_s
  double rms_step_deg = 0.0;            ///< attitude step against the integrated rates, at lag_s
  double rms_step_unshifted_deg = 0.0;  ///< the same at lag 0
  std::size_t steps = 0;                ///< pose steps that entered the fit
  std::string note;                     ///< why it is not valid
};

/// The lag in [-max_lag_s, max_lag_s] (grid of step_s, then a parabola through
/// the best three) minimising the RMS over the pose steps of
/// |log(R_k^T R_k+1) - integral of the gyroscope over [t_k - lag, t_k+1 - lag]|
/// (rates linear between samples). Steps whose shifted interval leaves the
/// IMU's span are skipped. Not valid with fewer than `min_steps` steps, or
/// where the rates do not turn at all (no turn, no lag to see).
AttitudeLagFit estimateAttitudeLag(std::span<const StampedPose> poses, std::span<const ImuSample> imu,
                                   double max_lag_s = 0.2, double step_s = 0.005, std::size_t min_steps = 20);

/// The rotations of `poses` taken lag_s later: R(t_k + lag_s), slerped between
/// the neighbouring poses (extrapolated on the end steps), which undoes a lag
/// of lag_s. Stamps and positions unchanged.
std::vector<StampedPose> advanceAttitudes(std::span<const StampedPose> poses, double lag_s);

}  // namespace fcvio::sim
