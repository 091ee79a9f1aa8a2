#pragma once
// The run pipeline: simulate a drive, run the window filter over it, record
// every frame against the ground truth and compute the metrics. A library: it
// returns a RunResult; writing files is in runner/outputs.hpp, printing in the
// app. Runs are deterministic for a given config (all seeds are in it).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/core/types.hpp"
#include "fcvio/filter/initializer.hpp"
#include "fcvio/filter/vio_filter.hpp"
#include "fcvio/frontend/camera_model.hpp"
#include "fcvio/odometry/odometry.hpp"
#include "fcvio/runner/run_metrics.hpp"
#include "fcvio/sim/attitude_lag.hpp"

namespace fcvio::sim {
struct SimulatedDataset;
}  // namespace fcvio::sim

namespace fcvio::runner {

/// Progress after each processed frame (frame 0 included).
struct Progress {
  int frames_done = 0;
  int frames_total = 0;
  double elapsed_s = 0;  ///< wall time since the filter started
};

/// Frames whose time since the first frame lies in (begin_ns, end_ns] lose
/// all their features (a tunnel, a covered lens): a test of coasting.
struct FrameDropout {
  TimestampNs begin_ns = 0;
  TimestampNs end_ns = 0;
};

struct RunOptions {
  /// Overrides every simulator seed and the RANSAC seed (see applySeed).
  std::optional<std::uint64_t> seed;
  /// Called after every frame; may be empty.
  std::function<void(const Progress&)> progress;
  /// Simulated runs only: remove the features of these frames.
  std::optional<FrameDropout> dropout;
};

/// Derives every random stream's seed from one number N: stream s (1-based,
/// fixed order: trajectory, scene, imu, imu_bias, camera, outliers, traffic,
/// bucketing, ransac) gets N * 16 + s, so streams stay distinct for any N.
void applySeed(config::Config& config, std::uint64_t seed);

/// One camera frame: filter output beside the ground truth (world frame).
struct FrameRecord {
  TimestampNs t_ns = 0;
  filter::FrameReport report;  ///< frame 0: kind kInitialized, feature count only
  Pose T_w_i_est, T_w_i_gt;    ///< IMU poses
  Pose T_w_c_est, T_w_c_gt;    ///< camera (cam0) poses, T_w_i * T_i_c
  Pose T_w_i_imu_only;         ///< IMU-only dead reckoning from the same initial state and biases
                               ///< over the same noisy IMU (imu::propagate, the filter's hold setting)
  Pose T_w_c_imu_only;         ///< its camera pose
  Eigen::Vector3d v_w_est = Eigen::Vector3d::Zero(), v_w_gt = Eigen::Vector3d::Zero();
  Eigen::Vector3d ba_est = Eigen::Vector3d::Zero(), bg_est = Eigen::Vector3d::Zero();  ///< the filter's biases
  double speed_est_mps = 0;                                                            ///< |v_w_est|
  double speed_gt_mps = 0;                                                             ///< |v_w_gt|
  double speed_err_mps = 0;                                                            ///< speed_est - speed_gt
  double pos_err_m = 0;              ///< |p_w_i_est - p_w_i_gt| (unaligned, IMU origin)
  double camera_height_est_m = 0;    ///< the filter's camera-height state, m
  double camera_height_sigma_m = 0;  ///< its std, m
  /// NEES of the newest pose [dp; dth], dp = p_gt - p_est, dth = Log(q_est^-1 q_gt),
  /// with the covariance blocks p1 (0..2) and th1 (6..8). E = 6 when consistent.
  double nees_pose = 0;
};

/// One change a run on a recorded dataset makes to the config's filter
/// settings (runner/run_recording.hpp), with the rule that produced it.
struct ConfigAdjustment {
  std::string key;  ///< dotted config key, e.g. "filter.imu.accel_noise_density"
  double configured = 0, effective = 0;
  std::string rule;  ///< effective from configured, in words and numbers
};

/// What a run on a recorded dataset adds to metrics.json (runner/run_recording.hpp)
/// and to the header of its config.yaml.
struct RecordingInfo {
  std::string dataset;         ///< "kitti" | "euroc" | ...
  std::string recording;       ///< the recording's name
  std::string method;          ///< runner::applyMethod name
  std::string features;        ///< "sim" (semi-synthetic)
  int run = 0;                 ///< Monte Carlo run index
  std::uint64_t run_seed = 0;  ///< seed derived from (recording, run)
  std::uint64_t imu_noise_seed = 0;
  double imu_noise_accel_sigma_mps2 = 0, imu_noise_gyro_sigma_dps = 0;
  bool imu_noise_enabled = true;
  /// The white noise densities the filter used: the config's, plus the
  /// injected noise in quadrature (runner/run_recording.hpp).
  double filter_accel_noise_density = 0, filter_gyro_noise_density = 0;
  /// The bias prior sigmas the filter used: the config's, raised to the
  /// recording's hint (datasets::Recording::gyro_bias_hint_radps).
  double filter_gyro_bias_prior_radps = 0, filter_accel_bias_prior_mps2 = 0;
  int first_frame = 0;  ///< index of the first recording frame used
  std::string initialization;
  std::vector<std::string> warnings;  ///< the reader's warnings
  /// config.yaml only: what this run changed (RunResult::config holds the
  /// result), and whether the config given already held them.
  std::vector<ConfigAdjustment> config_adjustments;
  bool config_was_effective = false;
};

struct RunResult {
  config::Config config;              ///< the effective config (seed applied; for a recorded dataset
                                      ///< also its rig and adjustments): what config.yaml holds
  std::optional<std::uint64_t> seed;  ///< the --seed override, if any
  Pose T_i_c;                         ///< camera in IMU used for the camera poses
  std::vector<FrameRecord> frames;
  RunMetrics metrics;
  double sim_wall_time_s = 0;  ///< time to simulate the dataset
  /// --features sim on a recording: the lag its attitudes were advanced by, s,
  /// and its estimate (semi_synthetic.estimate_attitude_lag).
  std::optional<double> semi_synthetic_attitude_lag_s;
  std::optional<sim::AttitudeLagFit> semi_synthetic_attitude_lag;
  /// --features sim on a road recording: the stretches whose recorded motion
  /// was rebuilt as a car's (semi_synthetic.repair_faults; pose indices from
  /// the first frame used).
  std::vector<sim::MotionFault> semi_synthetic_faults;
  double wall_time_s = 0;  ///< time in the filter (initialize + processFrame)
  /// Images: wall time of the whole stream, first image to last result
  /// (decoding, front-end and filter, on every thread; 0 otherwise).
  double stream_wall_time_s = 0;
  double ms_per_frame = 0;                 ///< 1000 wall_time_s / frames
  double realtime_factor = 0;              ///< duration_s / wall_time_s (> 1: faster than real time)
  std::optional<RecordingInfo> recording;  ///< set by runRecording
  /// False for a recording without ground truth: the GT columns are empty,
  /// the error metrics NaN, no groundtruth_* files are written.
  bool has_ground_truth = true;
  /// filter.init.mode self: how the filter started (rest or moving, the
  /// prior's sigmas); empty with groundtruth.
  std::optional<filter::SelfInitResult> self_init;
  int first_filter_frame = 0;  ///< index of the frame the filter started at (frames before: initialising)
};

/// Simulates config.sim, initialises the filter (filter.init.mode: from its
/// own sensors, or from the ground truth at the first frame), feeds every frame with the IMU samples
/// in (t_prev, t_k], and evaluates. Throws fcvio::Error (bad config, filter
/// input errors, fewer than 2 frames).
RunResult runSimulated(const config::Config& config, const RunOptions& options = {});

/// The simulator's ground truth at each of its frames.
std::vector<ImuState> simulatedFrameTruth(const sim::SimulatedDataset& data);

/// The frames a run gives the streaming facade: their times (camera clock)
/// and how frame k goes in (addFeatures, or addImage of its decoded image).
struct FrameFeed {
  std::vector<TimestampNs> times;
  std::function<void(odometry::Odometry&, std::size_t)> add;
  frontend::RadTan distortion;  ///< of the images `add` gives
};

/// The core shared by runSimulated and runRecording, through the streaming
/// facade (odometry/odometry.hpp, the library user's path): feeds every frame
/// after the IMU samples up to the first at or after it, then the rest of the
/// IMU, and flushes. The filter starts as config.filter.init.mode says
/// ("groundtruth": from truth at the first frame, Odometry::setInitialState;
/// "self": from the sensors of the first window_s, the frames before the
/// filter's first reported as kInitialising). Records every frame the facade
/// did not drop (a dropped one becomes a warning of result.recording) and
/// evaluates into `result` (whose config is used; frames, metrics, T_i_c and
/// timing are set). truth: the ground-truth state of each frame, for
/// evaluation only in self mode, where it may be empty (no ground truth). A
/// self-initialised estimate is recorded after aligning its first pose to the
/// ground truth's in position and yaw (eval/first_pose.hpp). Returns the
/// facade's results. Throws fcvio::Error (fewer than 2 frames, 3 for self, no
/// IMU, filter input errors, groundtruth mode without ground truth).
std::vector<odometry::Result> runOdometry(const filter::Rig& rig, const FrameFeed& feed,
                                          const std::vector<ImuSample>& imu, const std::vector<ImuState>& truth,
                                          const std::function<void(const Progress&)>& progress, RunResult& result);

/// runOdometry over features (Odometry::addFeatures).
void runFilterOverFrames(const filter::Rig& rig, const std::vector<FrameObservations>& frames,
                         const std::vector<ImuSample>& imu, const std::vector<ImuState>& truth,
                         const std::function<void(const Progress&)>& progress, RunResult& result);

/// Computes the metrics of recorded frames (used by runSimulated), from the
/// first frame that is not kInitialising; without ground truth only counts,
/// times and the estimate's path length (errors NaN).
RunMetrics computeMetrics(const std::vector<FrameRecord>& frames, bool has_ground_truth = true);

/// Camera trajectories expressed in the frame of the first ground-truth camera
/// pose (so the first ground-truth pose is the identity, as in KITTI).
std::vector<StampedPose> estimatedCameraTrajectory(const RunResult& result);
std::vector<StampedPose> groundTruthCameraTrajectory(const RunResult& result);
/// IMU-only dead reckoning over the same noisy IMU (FrameRecord::T_w_c_imu_only).
std::vector<StampedPose> imuOnlyCameraTrajectory(const RunResult& result);

}  // namespace fcvio::runner
