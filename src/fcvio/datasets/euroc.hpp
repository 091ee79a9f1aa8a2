#pragma once
// EuRoC MAV dataset reader (ASL folder layout):
//   <path>/mav0/<camera>/data.csv      "#timestamp [ns],filename"
//   <path>/mav0/<camera>/data/*.png
//   <path>/mav0/<camera>/sensor.yaml   intrinsics [fu fv cu cv], radial-tangential
//                                      distortion [k1 k2 p1 p2], resolution, T_BS, rate_hz
//   <path>/mav0/imu0/data.csv          timestamp [ns], w_RS_S xyz [rad/s], a_RS_S xyz [m/s^2]
//   <path>/mav0/imu0/sensor.yaml       T_BS (identity in EuRoC: the IMU is the body frame)
//   <path>/mav0/state_groundtruth_estimate0/data.csv  (optional) timestamp, p_RS_R xyz,
//                                      q_RS_R wxyz, v_RS_R xyz, b_w xyz, b_a xyz
// T_BS maps sensor coordinates into the body frame B (x_B = T_BS * x_S). The
// Recording's IMU frame i is the imu0 sensor frame, so T_i_c = T_B_imu^-1 T_B_cam
// and the ground-truth pose T_w_i = T_w_B T_B_imu (T_w_B = T_R_S T_B_S^-1 of the
// ground-truth sensor). The world is EuRoC's Vicon frame R, used as it is: the
// reader measures how far its z axis is from the gravity the IMU feels at rest
// and reports the tilt as a warning; it never rotates the data.
//
// CSV rules: lines starting with '#' and blank lines are skipped, CRLF is
// accepted, rows need exactly the expected columns of finite numbers, and
// timestamps must strictly increase; anything else throws fcvio::Error
// "path:line: what". Missing files throw an Error naming the path.

#include <optional>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/datasets/recording.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::datasets {

struct EurocOptions {
  std::string path;             ///< sequence folder that holds mav0/
  std::string groundtruth;      ///< optional TUM file (t x y z qx qy qz qw of the body in the
                                ///< world); when set it replaces state_groundtruth_estimate0/data.csv
  std::string camera = "cam0";  ///< camera folder under mav0/
  /// The user's calibration instead of <camera>/sensor.yaml and the T_BS of
  /// both sensor.yaml files (intrinsics, distortion, T_i_c), its time shift
  /// added to every frame time of <camera>/data.csv before ground truth is
  /// looked up at them. Unset: the dataset's own, no shift.
  std::optional<RigCalibration> calibration{};
};

/// Reads a sequence. Frames outside the ground-truth time range are dropped
/// (with a warning), so frame_times, image_paths, gt_T_w_i and gt_v_w stay
/// parallel. Without any ground truth the gt vectors are empty (and a warning says so).
Recording loadEuroc(const EurocOptions& options);

// ---- The pieces, public for tests and tools. ----

/// One camera frame of <camera>/data.csv.
struct EurocFrame {
  TimestampNs t_ns = 0;
  std::string filename;  ///< relative to <camera>/data/
};

/// Calibration of one camera from its sensor.yaml.
struct EurocCameraCalib {
  geometry::PinholeCamera camera;  ///< K from fu fv cu cv, width/height from resolution
  RadTanDistortion distortion;
  Pose T_B_S;            ///< camera in the body frame
  double rate_hz = 0.0;  ///< 0 when the file does not give it
};

std::vector<EurocFrame> readEurocCameraCsv(const std::string& path);
std::vector<ImuSample> readEurocImuCsv(const std::string& path);
/// The 17-column state_groundtruth_estimate0/data.csv: body pose and velocity
/// (T_BS of the ground-truth sensor is applied by loadEuroc, not here); the
/// biases are left zero.
std::vector<StampedImuState> readEurocGroundTruthCsv(const std::string& path);

/// T_BS of any EuRoC sensor.yaml ("%YAML:1.0" header accepted). Rejects a
/// matrix that is not 4x4, not a rotation (|R^T R - I| > 1e-4, det < 0) or
/// whose last row is not 0 0 0 1.
Pose readEurocSensorExtrinsics(const std::string& path);
/// Intrinsics, distortion, resolution and T_BS of a camera sensor.yaml;
/// camera_model must be pinhole and distortion_model radial-tangential.
EurocCameraCalib readEurocCameraYaml(const std::string& path);

// The same on a file's text; `source` (the path) names it in error messages.
std::vector<EurocFrame> parseEurocCameraCsv(const std::string& text, const std::string& source);
std::vector<ImuSample> parseEurocImuCsv(const std::string& text, const std::string& source);
std::vector<StampedImuState> parseEurocGroundTruthCsv(const std::string& text, const std::string& source);
Pose parseEurocSensorExtrinsics(const std::string& text, const std::string& source);
EurocCameraCalib parseEurocCameraYaml(const std::string& text, const std::string& source);

/// Ground truth from poses (a TUM file): velocity by central differences
/// (one-sided at the ends). Needs at least two poses.
std::vector<StampedImuState> groundTruthFromPoses(const std::vector<StampedPose>& poses);

/// Ground truth at time t (imuStateAt, core/state_interpolation.hpp), stamped t.
/// Throws when t is outside [front().t_ns, back().t_ns] or gt is empty.
StampedImuState interpolateGroundTruth(const std::vector<StampedImuState>& gt, TimestampNs t_ns);

/// How well the world's z axis matches the gravity the IMU measures at rest.
struct GravityCheck {
  bool rest_found = false;                             ///< false: not enough samples at rest to judge
  std::size_t samples = 0;                             ///< IMU samples used
  Eigen::Vector3d mean_f_w = Eigen::Vector3d::Zero();  ///< mean R_w_i a_m at rest, m/s^2
  double tilt_deg = 0.0;                               ///< angle between mean_f_w and +z (includes accelerometer bias:
                                                       ///< 0.1 m/s^2 horizontal bias reads as 0.58 deg)
};

/// Uses the frame intervals where ground truth says the body is at rest
/// (speed < 0.05 m/s, rotation between frames < 0.2 deg) and averages
/// R_w_i a_m over the IMU samples in them; needs >= 50 samples (0.25 s at 200 Hz).
GravityCheck checkGravityAlignment(const Recording& rec);

}  // namespace fcvio::datasets
