#pragma once
// A recorded dataset in memory, whatever its on-disk format (KITTI raw,
// EuRoC): the IMU stream, the camera frames, the rig, and ground truth. The
// runner turns a Recording into filter input the same way for every format.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::datasets {

/// Radial-tangential (plumb bob) distortion of the raw images; all zero for
/// rectified images (KITTI).
struct RadTanDistortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0;
  bool isZero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0; }
};

/// A camera-IMU calibration that replaces a recording's own (the user's, e.g.
/// from Kalibr: datasets/kalibr.hpp).
struct RigCalibration {
  geometry::PinholeCamera camera;  ///< intrinsics and resolution of the raw images
  RadTanDistortion distortion;
  Pose T_i_c;  ///< camera in the IMU frame: x_i = T_i_c * x_c
  /// The camera's clock offset: t_imu = t_cam + camera_time_shift_s (Kalibr's
  /// timeshift_cam_imu). A reader applies it to every camera timestamp before
  /// anything else uses them; a streaming consumer adds it to each image stamp.
  double camera_time_shift_s = 0.0;
  std::string source;  ///< the file it came from, for messages
};

struct Recording {
  std::string name;                      ///< e.g. "2011_09_26_drive_0005_sync"
  std::vector<ImuSample> imu;            ///< strictly increasing time, IMU frame
  std::vector<TimestampNs> frame_times;  ///< camera frame times, strictly increasing
  std::vector<std::string> image_paths;  ///< parallel to frame_times; empty when no images exist
  geometry::PinholeCamera camera;        ///< intrinsics of the chosen camera (undistorted / rectified)
  RadTanDistortion distortion;           ///< of the raw images (zero for KITTI)
  Pose T_i_c;                            ///< camera in the IMU frame: x_i = T_i_c * x_c
  /// Ground truth at the frame times (may be empty if the dataset has none):
  /// IMU poses in a gravity-aligned world frame with z up (g_w = (0, 0, -g)).
  std::vector<StampedPose> gt_T_w_i;
  std::vector<Eigen::Vector3d> gt_v_w;  ///< IMU velocity in the world, m/s, at the frame times
  /// Frame index of the first frame whose ground truth and IMU are real
  /// measurements (KITTI: leading OXTS packets with modes -1 are skipped).
  std::size_t first_valid_frame = 0;
  std::vector<std::string> warnings;  ///< repairs and oddities, one line each, naming file and line
  /// The camera time shift already added to frame_times (RigCalibration), s.
  double camera_time_shift_s = 0.0;
  /// What the IMU's class says about its initial biases (1-sigma; 0 = no
  /// hint): a filter prior must not be tighter. KITTI's OXTS: none (the
  /// defaults fit it); EuRoC's MEMS ADIS16448: degrees per second.
  double gyro_bias_hint_radps = 0.0;
  double accel_bias_hint_mps2 = 0.0;
  /// Whether the camera rides on a road vehicle (KITTI) or not (EuRoC's
  /// drone): without a road under it there is no road-plane measurement.
  bool on_road = false;
};

/// Median spacing of increasing times (camera frames, IMU samples), s; 0 with
/// fewer than two.
double medianSpacingSeconds(const std::vector<TimestampNs>& times);

}  // namespace fcvio::datasets
