#pragma once
// A moving start settled by the filter itself (filter.init.settle_s).
//
// At a moving start the mean accelerometer is gravity plus the car's own
// acceleration, which nothing in the start's window separates: KITTI 0027
// speeds up at 0.55 m/s^2 in its first second and starts 4 deg off in pitch.
// The filter learns gravity within seconds (the road's speed sees the leak
// of a wrong pitch into the forward acceleration), but the trajectory of
// those seconds keeps the tilt it was flown with. Settling runs the filter
// over the first settle_s, carries its attitude (and optionally its
// velocity) back to the start through the gyroscope and the accelerometer,
// and restarts from there: the start's tilt becomes the filter's a few
// seconds later, less the gyroscope's drift over them. Yaw and position stay
// the start's (gauges). Pure function; no I/O.

#include <span>
#include <string>

#include "fcvio/core/types.hpp"
#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/vio_filter.hpp"
#include "fcvio/filter/window_state.hpp"
#include "fcvio/imu/propagation.hpp"

namespace fcvio::filter {

/// The start and what the filter made of the seconds after it.
struct SettleInput {
  InitialState start;               ///< the self-initialised state at t_start_ns
  imu::Matrix15d start_covariance;  ///< its prior, [dp, dv, dth, dba, dbg]
  TimestampNs t_start_ns = 0;
  WindowState end;                 ///< the filter's state at t_end_ns (newest pose = pose1)
  ErrorCovariance end_covariance;  ///< and its covariance
  TimestampNs t_end_ns = 0;
  ImuSample held;                  ///< the IMU sample at or before t_start_ns
  std::span<const ImuSample> imu;  ///< the samples in (t_start_ns, t_end_ns]
};

struct SettledStart {
  InitialState state;
  imu::Matrix15d covariance;
  double tilt_change_deg = 0.0;   ///< angle between the start's up and the settled one's
  double speed_change_mps = 0.0;  ///< settled minus the start's speed (0 without init.settle_speed)
  double sigma_tilt_rad = 0.0;
  double sigma_speed_mps = 0.0;
  std::string summary;
};

/// Carries the end state back to t_start (gyro minus the end's bg; with
/// init.settle_speed the accelerometer minus the end's ba too), keeps the
/// start's yaw, position and body-frame velocity, takes the end's bg (and
/// with settle_speed its ba) as the start's, and keeps the start's prior
/// except for the tilt (the end's tilt std plus the gyro bias std over the
/// interval, at least init.settle_min_tilt_sigma_deg; the velocity's block
/// turned with the velocity) and, with settle_speed, the speed along the
/// motion. With settle_speed and settle_correlated the speed, tilt and bias
/// blocks are instead the end's covariance (its tilt block raised by the
/// floor) carried back through the numerical Jacobian of the same
/// integration, plus the IMU's white noise over the interval: a tilt error
/// at the end returns with the speed error it causes, and the restarted
/// filter corrects both from the same road rows. Throws fcvio::Error when
/// t_end_ns <= t_start_ns.
SettledStart settleStart(const FilterParams& params, const SettleInput& input);

}  // namespace fcvio::filter
