#pragma once
// The summary numbers of a run and their one field listing: metrics.json
// (runner/outputs.hpp), the bench's results.csv and its persisted rows
// (apps/bench_resume.hpp) all walk forEachMetric, so a key is spelled once.

#include <cstddef>

namespace fcvio::runner {

/// Summary numbers. Trajectory metrics (the IMU-only ones too) are on the camera
/// (cam0) poses, the trajectory the output files hold; NaN where undefined
/// (zero path length, no valid NEES).
struct RunMetrics {
  int frames = 0;
  double duration_s = 0;              ///< t_last - t_first of the frames
  double path_length_m = 0;           ///< ground-truth camera path length
  double ate_rmse_m = 0;              ///< ATE RMSE after SE(3) alignment
  double ate_rmse_unaligned_m = 0;    ///< ATE RMSE with no alignment (both start at the same pose)
  double ate_sim3_rmse_m = 0;         ///< ATE RMSE after Sim(3) alignment
  double sim3_scale = 1;              ///< the Sim(3) scale
  double final_drift_pct = 0;         ///< 100 |p_est_end - p_gt_end| / path length
  double end_error_m = 0;             ///< |p_est_end - p_gt_end|
  double rotation_error_end_deg = 0;  ///< |Log(q_est_end^-1 q_gt_end)|
  double rpe_trans_rmse_m = 0;        ///< RPE over 1 frame, translation RMSE
  double rpe_rot_rmse_deg = 0;        ///< RPE over 1 frame, rotation RMSE
  int segment_pairs = 0;              ///< 100 m segments evaluated (0: path too short)
  double segment_trans_pct = 0;       ///< mean translation error over 100 m segments, %
  double segment_rot_deg_per_m = 0;   ///< mean rotation error over 100 m segments, deg/m
  /// The paper's protocol on eval::kittiOdometryError: 100 m from every frame (double).
  int paper100_pairs = 0;
  double paper100_trans_pct = 0, paper100_rot_deg_per_m = 0;  ///< NaN when no pair
  /// The KITTI devkit protocol: 100..800 m, every 10th frame, float as the devkit.
  int devkit_pairs = 0;
  double devkit_trans_pct = 0, devkit_rot_deg_per_m = 0;  ///< NaN when no pair
  double speed_err_rms_mps = 0, speed_err_max_mps = 0, speed_err_final_mps = 0;
  double pos_err_max_m = 0, pos_err_final_m = 0;  ///< IMU position error, unaligned
  double nees_pose_mean = 0;                      ///< mean NEES over frames 1.. (6 when consistent)
  double nees_pose_frac_chi2_95 = 0;              ///< fraction of frames with NEES under 12.592 (chi2 6 dof, 95 %)
  double imu_only_final_drift_pct = 0;
  double imu_only_end_error_m = 0;
  double imu_only_ate_rmse_unaligned_m = 0;
  int frames_vision = 0, frames_standstill = 0, frames_coasted = 0, frames_rejected = 0;
  /// Self-initialisation: frames before the filter's first (reported, not
  /// evaluated; every trajectory metric starts at the filter's first frame).
  int frames_initialising = 0;
  /// After aligning the first estimated camera pose to the ground truth's in
  /// position and yaw only (eval/first_pose.hpp): the errors a self-initialised
  /// run is judged by (with --init groundtruth the first poses agree already).
  double first_pose_end_error_m = 0, first_pose_final_drift_pct = 0, first_pose_ate_rmse_m = 0;
  /// Time from the run's first frame after which |speed error| stays below
  /// 0.3 m/s to the end; NaN: never.
  double time_to_speed_err_0p3_s = 0;
  /// Path length of the estimated camera trajectory, m (runs without ground truth have no other).
  double estimate_path_length_m = 0;
};

/// Calls visit(key, member) for every field of RunMetrics (const or not), in
/// the column order of results.csv. The key is the field's name in every file.
template <class Metrics, class Visit>
constexpr void forEachMetric(Metrics& m, Visit&& visit) {
  visit("frames", m.frames);
  visit("path_length_m", m.path_length_m);
  visit("paper_100m_pairs", m.paper100_pairs);
  visit("paper_100m_trans_pct", m.paper100_trans_pct);
  visit("paper_100m_rot_deg_per_m", m.paper100_rot_deg_per_m);
  visit("kitti_devkit_pairs", m.devkit_pairs);
  visit("kitti_devkit_trans_pct", m.devkit_trans_pct);
  visit("kitti_devkit_rot_deg_per_m", m.devkit_rot_deg_per_m);
  visit("segment_100m_pairs", m.segment_pairs);
  visit("segment_100m_trans_pct", m.segment_trans_pct);
  visit("segment_100m_rot_deg_per_m", m.segment_rot_deg_per_m);
  visit("ate_rmse_m", m.ate_rmse_m);
  visit("ate_sim3_rmse_m", m.ate_sim3_rmse_m);
  visit("sim3_scale", m.sim3_scale);
  visit("final_drift_pct", m.final_drift_pct);
  visit("end_error_m", m.end_error_m);
  visit("rotation_error_end_deg", m.rotation_error_end_deg);
  visit("rpe_trans_rmse_m", m.rpe_trans_rmse_m);
  visit("rpe_rot_rmse_deg", m.rpe_rot_rmse_deg);
  visit("speed_err_rms_mps", m.speed_err_rms_mps);
  visit("speed_err_max_mps", m.speed_err_max_mps);
  visit("nees_pose_mean", m.nees_pose_mean);
  visit("imu_only_final_drift_pct", m.imu_only_final_drift_pct);
  visit("imu_only_end_error_m", m.imu_only_end_error_m);
  visit("frames_vision", m.frames_vision);
  visit("frames_standstill", m.frames_standstill);
  visit("frames_coasted", m.frames_coasted);
  visit("frames_rejected", m.frames_rejected);
  // After the 28 columns results.csv had before it took the whole listing, so
  // that those keep their positions.
  visit("duration_s", m.duration_s);
  visit("ate_rmse_unaligned_m", m.ate_rmse_unaligned_m);
  visit("speed_err_final_mps", m.speed_err_final_mps);
  visit("pos_err_max_m", m.pos_err_max_m);
  visit("pos_err_final_m", m.pos_err_final_m);
  visit("nees_pose_frac_chi2_95", m.nees_pose_frac_chi2_95);
  visit("imu_only_ate_rmse_unaligned_m", m.imu_only_ate_rmse_unaligned_m);
  visit("frames_initialising", m.frames_initialising);
  visit("first_pose_end_error_m", m.first_pose_end_error_m);
  visit("first_pose_final_drift_pct", m.first_pose_final_drift_pct);
  visit("first_pose_ate_rmse_m", m.first_pose_ate_rmse_m);
  visit("time_to_speed_err_0p3_s", m.time_to_speed_err_0p3_s);
  visit("estimate_path_length_m", m.estimate_path_length_m);
}

/// How many fields forEachMetric visits.
inline constexpr std::size_t kRunMetricCount = [] {
  RunMetrics m;
  std::size_t n = 0;
  forEachMetric(m, [&n](const char*, auto&) { ++n; });
  return n;
}();

namespace detail {
/// Converts to any field type: T{AnyField{}, ...} compiles for as many
/// initialisers as the aggregate T has members, and no more.
struct AnyField {
  template <class T>
  constexpr operator T() const noexcept {
    return T{};
  }
};
template <class T, class... Fields>
constexpr std::size_t aggregateMemberCount() {
  if constexpr (requires { T{Fields{}..., AnyField{}}; }) {
    return aggregateMemberCount<T, Fields..., AnyField>();
  } else {
    return sizeof...(Fields);
  }
}
}  // namespace detail

// A field added to RunMetrics but not to forEachMetric would be missing from
// every file: this stops the build instead (tests/runner checks that no
// member is listed twice).
static_assert(kRunMetricCount == detail::aggregateMemberCount<RunMetrics>(),
              "every RunMetrics field needs its line in forEachMetric");

}  // namespace fcvio::runner
