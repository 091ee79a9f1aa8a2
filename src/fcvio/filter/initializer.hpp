#pragma once
// Self-initialisation of the window filter from its own sensors: a short
// window of IMU samples and camera frames at the start of a run, never ground
// truth. Pure functions; no I/O, no OpenCV.
//
// World frame: z up (g_w = (0, 0, -g)), yaw and position zero at the filter's
// first frame (both are gauges: nothing observes them). At rest the mean
// accelerometer gives roll and pitch, the mean gyroscope the gyro bias, the
// velocity is zero. Moving, the accelerometer is averaged in the first frame's
// body frame (rotation compensated with the gyro, centripetal acceleration
// with the velocity estimate), the velocity DIRECTION comes from the epipolar
// geometry of the first and last frames of the window (gyro rotation known),
// and the speed from the road under the car (road_baseline.hpp: the camera
// height scales the triangulated road) or, without a road, from a configured
// guess with a large std.

#include <span>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/vio_filter.hpp"
#include "fcvio/imu/propagation.hpp"

namespace fcvio::filter {

/// Sensor data of the initialisation window.
struct InitWindow {
  std::span<const FrameObservations> frames;  ///< oldest first; the last is the filter's first frame
  ImuSample held;                             ///< the IMU sample at or before frames.front().t_ns
  std::span<const ImuSample> imu;             ///< samples in (frames.front().t_ns, frames.back().t_ns]
};

enum class StartKind { kRest, kMoving };
const char* toString(StartKind kind);

/// The initial state at the window's last frame, its prior covariance and how
/// it was found.
struct SelfInitResult {
  InitialState state;
  /// Covariance of [dp, dv, dth, dba, dbg] in the filter's conventions (dth
  /// the right perturbation of q_w_i, body frame).
  imu::Matrix15d covariance = imu::Matrix15d::Identity();
  StartKind kind = StartKind::kRest;
  // What the decision saw.
  double accel_std_mps2 = 0, gyro_std_radps = 0, gyro_mean_norm_radps = 0;
  double median_flow_px = 0;          ///< first to last frame of the window
  int flow_tracks = 0;                ///< tracks seen in both
  bool image_decided = false;         ///< false: too few tracks, the IMU alone decided
  int direction_inliers = 0;          ///< moving: epipolar inliers (0: no direction found)
  bool speed_from_road = false;       ///< moving: the speed came from the road (else the alignment or the guess)
  bool speed_from_alignment = false;  ///< moving, no road: the speed from the aligned scale
  int road_speed_inliers = 0;         ///< moving: road-plane inliers of that estimate (0: none)
  /// Moving with the road speed on (init.road_speed, filter.road, a camera
  /// height): the speed was meant to come from the road.
  /// Moving: gravity and velocity from the visual-inertial alignment
  /// (init.alignment), and the angle between its gravity and the mean
  /// accelerometer's; else why not.
  bool aligned = false;
  double alignment_tilt_change_deg = 0.0;
  int alignment_tracks = 0;
  double alignment_rms_px = 0.0;
  double alignment_chi2_per_dof = 0.0;  ///< the alignment's rows at their stds (shape and IMU agreeing: about 1)
  std::string alignment_note;
  bool road_speed_wanted = false;
  double road_tilt_change_deg = 0.0;  ///< init.road_tilt_sigma_deg: how far the road's normal moved gravity
  std::string road_speed_note;        ///< why the road gave no speed (empty when it did or was not wanted)
  /// Set by the caller that waited for a road speed (odometry.cpp): windows
  /// tried and the time from the first try's start frame to this one's.
  int start_attempts = 1;
  double road_speed_wait_s = 0.0;
  /// Set by the caller that settled the start (init.settle_s, odometry.cpp):
  /// over how long, and how far it moved the tilt and the speed.
  bool settled = false;
  double settle_span_s = 0.0, settle_tilt_change_deg = 0.0, settle_speed_change_mps = 0.0;
  // 1-sigma values of the prior, for the log.
  double sigma_tilt_rad = 0, sigma_yaw_rad = 0, sigma_position_m = 0;
  double sigma_speed_mps = 0, sigma_velocity_across_mps = 0;
  double sigma_accel_bias_mps2 = 0, sigma_gyro_bias_radps = 0;
  std::string summary;  ///< one line for the log and frames.csv
};

/// Initialises from the window. Throws fcvio::Error without IMU data in the
/// window or with non-finite input.
SelfInitResult selfInitialize(const FilterParams& params, const Rig& rig, const InitWindow& window);

// ---- Building blocks (exposed for tests) ------------------------------------

/// Attitude with zero yaw whose gravity matches the specific force f_i
/// measured at rest (f_i = R_w_i^T (0, 0, g)): R = Ry(pitch) Rx(roll).
Eigen::Quaterniond attitudeFromSpecificForce(const Eigen::Vector3d& f_i);

/// IMU statistics over the window: mean specific force in the FIRST sample
/// time's body frame (each reading rotated there with the gyro minus bg,
/// minus `centripetal_i(t)` when given), time weighted, the std per axis of
/// the raw readings, and the rotation from the first to the last frame.
struct ImuWindowStats {
  Eigen::Vector3d mean_f_i0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_gyro = Eigen::Vector3d::Zero();  ///< time-weighted mean reading
  double accel_std_mps2 = 0, gyro_std_radps = 0;
  Eigen::Quaterniond q_i0_i1 = Eigen::Quaterniond::Identity();  ///< rotation over the window
  double duration_s = 0;
  int samples = 0;
};
ImuWindowStats imuWindowStats(const InitWindow& window, const Eigen::Vector3d& bg, bool zero_order_hold,
                              const Eigen::Vector3d& v_i0 = Eigen::Vector3d::Zero());

/// Unit direction of the camera's motion from frame a to frame b, in camera a's
/// frame, from matched bearings (K^-1 [u v 1]) and the known rotation R_a_b:
/// each match gives one linear equation in the translation (epipolar
/// constraint), solved by the smallest singular vector over 2-point RANSAC
/// inliers; the sign puts the points in front of both cameras.
struct DirectionEstimate {
  bool found = false;
  Eigen::Vector3d direction_a = Eigen::Vector3d::Zero();
  int inliers = 0;
};
DirectionEstimate translationDirection(const std::vector<Eigen::Vector3d>& bearings_a,
                                       const std::vector<Eigen::Vector3d>& bearings_b, const Eigen::Matrix3d& R_a_b,
                                       double inlier_threshold, int hypotheses, int min_tracks, std::uint64_t seed);

}  // namespace fcvio::filter
