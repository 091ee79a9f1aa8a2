// runSimulated: simulate, filter, record, evaluate.

#include "fcvio/runner/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <type_traits>

#include "fcvio/core/error.hpp"
#include "fcvio/core/state_interpolation.hpp"
#include "fcvio/eval/first_pose.hpp"
#include "fcvio/eval/kitti_odometry.hpp"
#include "fcvio/eval/metrics.hpp"
#include "fcvio/imu/propagation.hpp"
#include "fcvio/sim/simulator.hpp"

namespace fcvio::runner {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Eigen::Vector3d entryOr(const std::vector<Eigen::Vector3d>& v, std::size_t k) {
  return k < v.size() ? v[k] : Eigen::Vector3d::Zero();
}

/// The simulator's ground truth (parallel vectors) as one state series.
std::vector<StampedImuState> groundTruthSeries(const sim::SimulatedDataset& d) {
  std::vector<StampedImuState> series;
  series.reserve(d.gt_T_w_i.size());
  for (std::size_t k = 0; k < d.gt_T_w_i.size(); ++k) {
    series.push_back({d.gt_T_w_i[k].t_ns, ImuState{d.gt_T_w_i[k].pose, entryOr(d.gt_v_w, k),
                                                   entryOr(d.gt_accel_bias, k), entryOr(d.gt_gyro_bias, k)}});
  }
  return series;
}

std::vector<StampedPose> inFirstGtCameraFrame(const RunResult& r, Pose FrameRecord::*camera_pose) {
  std::vector<StampedPose> out;
  if (r.frames.empty()) return out;
  // Without ground truth: in the first estimated camera frame.
  const Pose T_c0_w = (r.has_ground_truth ? r.frames.front().T_w_c_gt : r.frames.front().T_w_c_est).inverse();
  out.reserve(r.frames.size());
  for (const FrameRecord& f : r.frames) out.push_back({f.t_ns, T_c0_w * (f.*camera_pose)});
  return out;
}

}  // namespace

void applySeed(config::Config& config, std::uint64_t seed) {
  const auto derive = [seed](std::uint64_t stream) { return seed * 16 + stream; };
  config.sim.trajectory.seed = derive(1);
  config.sim.scene.seed = derive(2);
  config.sim.imu.seed = derive(3);
  config.sim.imu.bias_seed = derive(4);
  config.sim.camera.seed = derive(5);
  config.sim.outliers.seed = derive(6);
  config.sim.traffic.seed = derive(7);
  config.sim.bucketing.seed = derive(8);
  config.filter.ransac.seed = derive(9);
}

RunResult runSimulated(const config::Config& config_in, const RunOptions& options) {
  RunResult result;
  result.config = config_in;
  result.seed = options.seed;
  if (options.seed) applySeed(result.config, *options.seed);
  const config::Config& config = result.config;
  const filter::Rig rig = config.camera.toRig();

  // 1. Simulate the dataset.
  const Clock::time_point t_sim = Clock::now();
  const sim::SimulatedDataset data = sim::simulate(config.sim, rig.camera, rig.T_i_c);
  result.sim_wall_time_s = secondsSince(t_sim);
  if (data.frames.size() < 2) {
    throw Error("simulated drive has " + std::to_string(data.frames.size()) +
                " camera frames; at least 2 are needed (lengthen sim.trajectory.segments)");
  }
  const std::vector<ImuState> truth = simulatedFrameTruth(data);
  if (options.dropout) {
    std::vector<FrameObservations> frames = data.frames;
    const TimestampNs t0 = frames.front().t_ns;
    for (FrameObservations& f : frames) {
      const TimestampNs dt = f.t_ns - t0;
      if (dt > options.dropout->begin_ns && dt <= options.dropout->end_ns) f.features.clear();
    }
    runFilterOverFrames(rig, frames, data.imu, truth, options.progress, result);
    return result;
  }
  runFilterOverFrames(rig, data.frames, data.imu, truth, options.progress, result);
  return result;
}

std::vector<ImuState> simulatedFrameTruth(const sim::SimulatedDataset& data) {
  const std::vector<StampedImuState> gt = groundTruthSeries(data);
  if (gt.empty()) throw Error("simulated dataset has no ground truth");
  std::vector<ImuState> truth;
  truth.reserve(data.frames.size());
  for (const FrameObservations& f : data.frames) truth.push_back(imuStateAt(gt, f.t_ns));
  return truth;
}

namespace {

/// Metrics of a run without ground truth: counts, times, path length of the
/// estimate; every error is NaN.
RunMetrics metricsWithoutGroundTruth(std::span<const FrameRecord> frames, RunMetrics m) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Pose> cam_est;
  for (const FrameRecord& f : frames) {
    cam_est.push_back(f.T_w_c_est);
    switch (f.report.kind) {
      case filter::UpdateKind::kVision: ++m.frames_vision; break;
      case filter::UpdateKind::kStandstill: ++m.frames_standstill; break;
      case filter::UpdateKind::kCoasted: ++m.frames_coasted; break;
      case filter::UpdateKind::kRejected: ++m.frames_rejected; break;
      case filter::UpdateKind::kInitialized: break;
      case filter::UpdateKind::kInitialising: break;
    }
  }
  m.path_length_m = nan;
  forEachMetric(m, [](const char* key, auto& value) {
    const std::string k = key;
    if constexpr (std::is_same_v<std::remove_reference_t<decltype(value)>, double>) {
      if (k != "duration_s") value = nan;
    } else if (k.ends_with("_pairs")) {
      value = 0;
    }
  });
  m.estimate_path_length_m = eval::pathLength(cam_est);
  return m;
}

}  // namespace

RunMetrics computeMetrics(const std::vector<FrameRecord>& all_frames, bool has_ground_truth) {
  if (all_frames.size() < 2) throw Error("computeMetrics: needs at least 2 frames");
  RunMetrics m;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  m.frames = static_cast<int>(all_frames.size());
  m.duration_s = nsToSeconds(all_frames.back().t_ns - all_frames.front().t_ns);
  // Frames before the filter's first (self-initialisation window) are counted,
  // not evaluated: their pose is the start's.
  std::size_t first = 0;
  while (first < all_frames.size() && all_frames[first].report.kind == filter::UpdateKind::kInitialising) ++first;
  m.frames_initialising = static_cast<int>(first);
  if (all_frames.size() - first < 2) throw Error("computeMetrics: needs at least 2 frames after the initialisation");
  const std::span<const FrameRecord> frames(all_frames.data() + first, all_frames.size() - first);
  if (!has_ground_truth) return metricsWithoutGroundTruth(frames, m);
  std::vector<Pose> cam_est, cam_gt, cam_imu_only;
  std::vector<double> speed_err, pos_err;
  double nees_sum = 0;
  int nees_n = 0, nees_in = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const FrameRecord& f = frames[k];
    cam_est.push_back(f.T_w_c_est);
    cam_gt.push_back(f.T_w_c_gt);
    cam_imu_only.push_back(f.T_w_c_imu_only);
    speed_err.push_back(f.speed_err_mps);
    pos_err.push_back(f.pos_err_m);
    if (k > 0 && std::isfinite(f.nees_pose)) {
      nees_sum += f.nees_pose;
      ++nees_n;
      if (f.nees_pose < 12.592) ++nees_in;
    }
    switch (f.report.kind) {
      case filter::UpdateKind::kVision: ++m.frames_vision; break;
      case filter::UpdateKind::kStandstill: ++m.frames_standstill; break;
      case filter::UpdateKind::kCoasted: ++m.frames_coasted; break;
      case filter::UpdateKind::kRejected: ++m.frames_rejected; break;
      case filter::UpdateKind::kInitialized: break;
      case filter::UpdateKind::kInitialising: break;
    }
  }
  const eval::AteResult ate = eval::absoluteTrajectoryError(cam_est, cam_gt, eval::Alignment::kSE3);
  const eval::AteResult sim3 = eval::absoluteTrajectoryError(cam_est, cam_gt, eval::Alignment::kSim3);
  const eval::DriftResult drift = eval::finalDrift(cam_est, cam_gt);
  const eval::RpeResult rpe = eval::relativePoseError(cam_est, cam_gt, 1);
  const eval::SegmentErrorResult seg = eval::segmentError(cam_est, cam_gt, 100.0);
  m.path_length_m = drift.path_length_m;
  m.ate_rmse_m = ate.rmse_m;
  m.ate_rmse_unaligned_m = ate.rmse_unaligned_m;
  m.ate_sim3_rmse_m = sim3.rmse_m;
  m.sim3_scale = sim3.alignment.scale;
  m.final_drift_pct = drift.final_drift_pct;
  m.end_error_m = drift.end_error_m;
  m.rotation_error_end_deg = drift.rotation_error_end_deg;
  m.rpe_trans_rmse_m = rpe.trans_rmse_m;
  m.rpe_rot_rmse_deg = rpe.rot_rmse_deg;
  m.segment_pairs = seg.pairs;
  m.segment_trans_pct = seg.trans_pct_mean;
  m.segment_rot_deg_per_m = seg.rot_deg_per_m_mean;
  const eval::KittiOdometryResult paper = eval::kittiOdometryError(cam_est, cam_gt, eval::SegmentProtocol::paper100m());
  m.paper100_pairs = paper.pairs;
  m.paper100_trans_pct = paper.pairs > 0 ? paper.trans_pct : nan;
  m.paper100_rot_deg_per_m = paper.pairs > 0 ? paper.rot_deg_per_m : nan;
  const eval::KittiOdometryResult devkit =
      eval::kittiOdometryError(cam_est, cam_gt, eval::SegmentProtocol::kittiDevkit());
  m.devkit_pairs = devkit.pairs;
  m.devkit_trans_pct = devkit.pairs > 0 ? devkit.trans_pct : nan;
  m.devkit_rot_deg_per_m = devkit.pairs > 0 ? devkit.rot_deg_per_m : nan;
  const eval::SeriesSummary se = eval::summarize(speed_err);
  m.speed_err_rms_mps = se.rms;
  m.speed_err_max_mps = se.max_abs;
  m.speed_err_final_mps = se.final;
  const eval::SeriesSummary pe = eval::summarize(pos_err);
  m.pos_err_max_m = pe.max_abs;
  m.pos_err_final_m = pe.final;
  m.nees_pose_mean = nees_n > 0 ? nees_sum / nees_n : std::numeric_limits<double>::quiet_NaN();
  m.nees_pose_frac_chi2_95 =
      nees_n > 0 ? static_cast<double>(nees_in) / nees_n : std::numeric_limits<double>::quiet_NaN();
  // IMU-only reference, same camera trajectory convention.
  const eval::DriftResult imu_drift = eval::finalDrift(cam_imu_only, cam_gt);
  m.imu_only_final_drift_pct = imu_drift.final_drift_pct;
  m.imu_only_end_error_m = imu_drift.end_error_m;
  m.imu_only_ate_rmse_unaligned_m = eval::absoluteTrajectoryError(cam_imu_only, cam_gt, eval::Alignment::kNone).rmse_m;
  // Self-initialised runs: the first pose aligned in position and yaw (gauges).
  const eval::FirstPoseResult fp = eval::firstPoseAlignedError(cam_est, cam_gt);
  m.first_pose_end_error_m = fp.end_error_m;
  m.first_pose_final_drift_pct = fp.final_drift_pct;
  m.first_pose_ate_rmse_m = fp.ate_rmse_m;
  std::vector<double> t_s;
  for (const FrameRecord& f : all_frames) t_s.push_back(nsToSeconds(f.t_ns - all_frames.front().t_ns));
  std::vector<double> all_speed_err;
  for (const FrameRecord& f : all_frames) all_speed_err.push_back(f.speed_err_mps);
  m.time_to_speed_err_0p3_s = eval::timeToStayBelow(t_s, all_speed_err, 0.3);
  m.estimate_path_length_m = eval::pathLength(cam_est);
  return m;
}

std::vector<StampedPose> estimatedCameraTrajectory(const RunResult& result) {
  return inFirstGtCameraFrame(result, &FrameRecord::T_w_c_est);
}

std::vector<StampedPose> imuOnlyCameraTrajectory(const RunResult& result) {
  return inFirstGtCameraFrame(result, &FrameRecord::T_w_c_imu_only);
}

std::vector<StampedPose> groundTruthCameraTrajectory(const RunResult& result) {
  return inFirstGtCameraFrame(result, &FrameRecord::T_w_c_gt);
}

}  // namespace fcvio::runner
