#pragma once
// The filter side of the streaming facade (odometry.hpp): starts the window
// filter, runs one frame, and turns the filter's state into a Result. No
// buffering here: the caller hands over each frame with its IMU interval.

#include <optional>
#include <span>
#include <string>

#include "fcvio/config/config.hpp"
#include "fcvio/filter/vio_filter.hpp"
#include "fcvio/odometry/odometry.hpp"

namespace fcvio::odometry {

/// A duration for a reason text: seconds to the millisecond ("2.100").
std::string durationText(double seconds);

/// Covariance of [dp1; dth1] (newest pose) from the window's error covariance.
Eigen::Matrix<double, 6, 6> newestPoseCovariance(const filter::ErrorCovariance& P);

class FrameStep {
 public:
  FrameStep(const config::Config& config, const filter::Rig& rig);

  bool started() const { return started_; }
  /// The filter's time: its newest frame's.
  TimestampNs time() const { return vio_.time(); }

  /// Starts the filter at `frame` from `state` (with this prior covariance of
  /// [dp, dv, dth, dba, dbg], else filter.prior's); `held` is the IMU sample at
  /// or before the frame. Fills r (status tracking).
  void start(const ImuState& state, const std::optional<imu::Matrix15d>& covariance, const FrameObservations& frame,
             const ImuSample& held, Result& r);
  /// A frame before the start: the start's state (no estimate of its own).
  void fillStart(const ImuState& state, Result& r) const;
  /// One frame with its IMU samples in (time(), frame.t_ns]; fills r. Keeps
  /// r.status and r.reason when the caller set them (coasting for an IMU gap).
  void run(const FrameObservations& frame, std::span<const ImuSample> imu, Result& r);
  /// Status lost after lost_after_s without a vision or standstill update, or
  /// with a non-finite estimate.
  void checkLost(double lost_after_s, Result& r) const;
  /// The window filter (its state and covariance: init_settle.hpp).
  const filter::VioFilter& filter() const { return vio_; }

 private:
  filter::VioFilter vio_;
  double camera_height_m_ = 0, camera_height_sigma_m_ = 0;  ///< the prior of the height state
  bool started_ = false;
  TimestampNs last_update_t_ = 0;  ///< the newest frame with a vision or standstill update (or the start)

  void fillEstimate(Result& r) const;
};

}  // namespace fcvio::odometry
