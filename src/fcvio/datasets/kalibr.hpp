#pragma once
// A user's own calibration from Kalibr (github.com/ethz-asl/kalibr), read
// instead of a recording's own: `fcvio run --dataset euroc --calib
// camchain-imucam.yaml --imu-calib imu.yaml`.
//
// camchain-imucam.yaml (kalibr_calibrate_imu_camera's output), per camera camN:
//   camera_model: pinhole            (the only model fcvio's camera has)
//   intrinsics: [fu, fv, pu, pv]     pixels
//   distortion_model: radtan         (equidistant and others: an error, the
//                                     front-end undistorts radial-tangential only)
//   distortion_coeffs: [k1, k2, r1, r2]
//   resolution: [width, height]
//   T_cam_imu: 4x4, rows as lists    maps IMU-frame points into the camera
//                                     frame: x_c = T_cam_imu x_i, so fcvio's
//                                     T_i_c (x_i = T_i_c x_c) is its inverse
//   timeshift_cam_imu: s             t_imu = t_cam + shift (optional, 0)
//   cam_overlaps, rostopic, T_cn_cnm1: accepted, unused
// imu.yaml, Kalibr's input form (top-level keys) or its output form (under imu0):
//   accelerometer_noise_density  m/s^2/sqrt(Hz)    continuous time, as fcvio's
//   accelerometer_random_walk    m/s^3/sqrt(Hz)    filter.imu densities
//   gyroscope_noise_density      rad/s/sqrt(Hz)
//   gyroscope_random_walk        rad/s^2/sqrt(Hz)
//   update_rate                  Hz (checked against the recorded IMU rate)
//   rostopic, model (calibrated), T_i_b, time_offset (0): accepted, unused
// Both accept OpenCV's "%YAML:1.0" first line. Every error names the file,
// the line and the key (io::YamlSection); unknown keys are errors.

#include <Eigen/Core>
#include <string>

#include "fcvio/core/types.hpp"
#include "fcvio/datasets/recording.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::datasets {

/// One camera of a Kalibr camchain, in fcvio's terms.
struct KalibrCamera {
  RigCalibration rig;         ///< camera, distortion, T_i_c = T_cam_imu^-1, the time shift
  Eigen::Matrix4d T_cam_imu;  ///< as in the file
};

/// The IMU noise of a Kalibr imu.yaml.
struct KalibrImu {
  double accelerometer_noise_density = 0.0;
  double accelerometer_random_walk = 0.0;
  double gyroscope_noise_density = 0.0;
  double gyroscope_random_walk = 0.0;
  double update_rate_hz = 0.0;
};

/// Camera `camera` (cam0, cam1, ...) of a camchain file.
KalibrCamera readKalibrCamchain(const std::string& path, const std::string& camera = "cam0");
KalibrImu readKalibrImu(const std::string& path);
// The same on a file's text; `source` (the path) names it in error messages.
KalibrCamera parseKalibrCamchain(const std::string& text, const std::string& source,
                                 const std::string& camera = "cam0");
KalibrImu parseKalibrImu(const std::string& text, const std::string& source);

}  // namespace fcvio::datasets
