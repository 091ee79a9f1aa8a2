#pragma once
// Output files of a run, all written atomically (io::writeTextAtomic) into one
// directory that is created if missing:
//   trajectory_kitti.txt, trajectory_tum.txt    estimated camera (cam0) poses T_c0_c
//   groundtruth_kitti.txt, groundtruth_tum.txt  ground-truth camera poses T_c0_c
//     (both in the frame c0 of the FIRST GROUND-TRUTH camera pose, so the first
//     ground-truth line is the identity; KITTI: 12 numbers of [R | p] per line,
//     TUM: "t x y z qx qy qz qw", t in s; see io/trajectory_io.hpp)
//   imu_only_tum.txt  IMU-only dead reckoning over the same noisy IMU, same frame
//   frames.csv    one row per frame (framesCsv below)
//   features.csv  one row per feature per frame (featuresCsv below)
//   metrics.json  summary (metricsJson below)
//   config.yaml   the effective config (seed override applied; configYaml
//                 below): `fcvio run --dataset sim --config DIR/config.yaml`
//                 repeats the run, and so does --dataset kitti|euroc with the
//                 recording's options for a run on a recorded dataset

#include <string>
#include <vector>

#include "fcvio/runner/run.hpp"

namespace fcvio::runner {

/// The column names of frames.csv, in order:
///   t_s             frame time, s (exact ns, 9 decimals)
///   kind            initialized | vision | standstill | coasted | rejected
///   features        features in the frame
///   three_view      tracks seen in all three window frames
///   usable          three-view tracks with non-degenerate geometry
///   inliers         features used in the final update
///   rejected        removed by RANSAC or the prior gate
///   median_flow_px  median feature motion between the two newest frames, px
///   speed_est_mps   |v| of the filter, m/s
///   speed_gt_mps    |v| of the ground truth, m/s
///   speed_err_mps   speed_est - speed_gt, m/s
///   pos_err_m       |p_est - p_gt| of the IMU, unaligned, m
///   nees_pose       NEES of the newest pose (6 dof; empty when undefined)
///   note            the filter's note (quoted when it holds a comma or quote)
///   tau             forward motion ratio |v| / (|gyro| + |v|) of the confidence
///   accel_norm_mps2 |accelerometer| of the newest IMU sample, m/s^2
///   gyro_norm_dps   |gyroscope| of the newest IMU sample, deg/s
///   v_cam_x_mps, v_cam_y_mps, v_cam_z_mps
///                   predicted camera velocity in the newest camera frame, m/s
///   nis             normalised innovation squared of the vision update (0: none)
///   nis_rows        its measurement rows (nis / nis_rows is about 1 when consistent)
///   road_applied    1 when the road-plane row was applied this frame
///   road_candidates three-view tracks that passed the road candidate tests
///   road_inliers    tracks on the fitted road plane (0: no plane)
///   road_distance_m camera's distance to the fitted road plane, m (0: none)
///   road_residual_m that distance minus the camera-height state, m
///   road_sigma_m    std of the road row, m
///   camera_height_est_m, camera_height_sigma_m
///                   the filter's camera-height state after the frame and its std, m
///   ba_x_mps2, ba_y_mps2, ba_z_mps2
///                   the filter's accelerometer bias, IMU frame, m/s^2
///   bg_x_radps, bg_y_radps, bg_z_radps
///                   the filter's gyroscope bias, IMU frame, rad/s
///   verr_x_mps, verr_y_mps, verr_z_mps
///                   velocity error v_est - v_gt in the true IMU frame, m/s
///   nhc_applied     1 when the non-holonomic rows were applied this frame (filter.nhc)
///   nhc_lateral_mps, nhc_vertical_mps
///                   the reference point's lateral and vertical velocity in the
///                   vehicle frame before those rows, m/s (0 with filter.nhc off)
const std::vector<std::string>& framesCsvColumns();

/// The column names of features.csv, in order:
///   frame        frame index (0-based, the row of frames.csv minus the header)
///   t_s          frame time, s
///   track_id     the front-end's track id
///   u_px, v_px   pixel (undistorted)
///   confidence   c = tau * angle between the motion and the bearing (rad; 0
///                when the motion direction is undefined, filter/confidence.hpp)
///   noise_scale  factor applied to its measurement noise variance
///   status       inlier (used in the update) | rejected (prior gate or RANSAC)
///                | unused (not in an update this frame)
const std::vector<std::string>& featuresCsvColumns();
std::string featuresCsv(const RunResult& result);

/// frames.csv content: the header row, then one row per frame. Numbers in
/// shortest round-trip form; deterministic.
std::string framesCsv(const RunResult& result);

/// metrics.json content (pretty-printed, keys sorted). Keys: fcvio_version,
/// seed (the override or null), seeds (every stream), trajectory_frame, every
/// RunMetrics field under its forEachMetric key (runner/run_metrics.hpp),
/// wall_time_s, sim_wall_time_s, stream_wall_time_s (images), ms_per_frame,
/// realtime_factor; for a
/// recorded dataset (result.recording) also dataset, recording, method,
/// features, run, run_seed, first_frame, initialization, imu_noise,
/// filter_imu_noise_density, filter_bias_prior_sigma, warnings.
/// Non-finite numbers are written as null.
std::string metricsJson(const RunResult& result);

/// config.yaml content: config::dumpConfig(result.config); for a recorded dataset
/// (result.recording) after a header whose first line is
/// kEffectiveRecordingConfigLine and whose comments list the adjustments of
/// the run with their rules (runner/run_recording.hpp).
std::string configYaml(const RunResult& result);

/// The line that marks a recorded run's config.yaml: its filter settings
/// already hold the recording's adjustments.
inline constexpr const char* kEffectiveRecordingConfigLine =
    "# fcvio: effective config of a run on a recorded dataset (recording adjustments applied)";

/// True when one line of `yaml_text` is kEffectiveRecordingConfigLine: a run
/// on it takes RecordingRunOptions::config_is_effective.
bool isEffectiveRecordingConfig(const std::string& yaml_text);

/// Creates `dir` (and parents) if missing; throws fcvio::Error naming the path
/// when that fails or `dir` is not a directory. Lets the app fail before a run.
void prepareOutputDirectory(const std::string& dir);

/// prepareOutputDirectory(dir), then writes the eight files. Throws
/// fcvio::Error naming the path on any failure.
void writeRunOutputs(const std::string& dir, const RunResult& result);

}  // namespace fcvio::runner
