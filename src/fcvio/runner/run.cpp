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

/// Covariance of [dp1; dth1] from the 27x27 error covariance.
Eigen::Matrix<double, 6, 6> poseCovariance(const filter::ErrorCovariance& P) {
  constexpr int p = filter::idx::kP1, th = filter::idx::kTh1;
  Eigen::Matrix<double, 6, 6> C;
  C.topLeftCorner<3, 3>() = P.block<3, 3>(p, p);
  C.topRightCorner<3, 3>() = P.block<3, 3>(p, th);
  C.bottomLeftCorner<3, 3>() = P.block<3, 3>(th, p);
  C.bottomRightCorner<3, 3>() = P.block<3, 3>(th, th);
  return C;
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

/// The filter's first frame with self-initialisation: the first frame at least
/// window_s after frame 0, at least frame 1 (the window needs two frames) and
/// at most the last but one (the filter must process a frame).
std::size_t selfInitFrame(const std::vector<FrameObservations>& frames, double window_s) {
  if (frames.size() < 3) {
    throw Error("self-initialisation needs at least 3 camera frames, the run has " + std::to_string(frames.size()) +
                " (use --init groundtruth)");
  }
  const TimestampNs t_end = frames.front().t_ns + secondsToNs(window_s);
  std::size_t k = 1;
  while (k + 2 < frames.size() && frames[k].t_ns < t_end) ++k;
  return k;
}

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

/// [dp1; dth1] covariance of a trajectory moved by a rotation about world z
/// (the first-pose alignment): dp rotates, dth (body frame) does not.
Eigen::Matrix<double, 6, 6> rotatedPoseCovariance(const Eigen::Matrix<double, 6, 6>& C, const Eigen::Matrix3d& R) {
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
  J.topLeftCorner<3, 3>() = R;
  return J * C * J.transpose();
}

}  // namespace

void runFilterOverFrames(const filter::Rig& rig, const std::vector<FrameObservations>& frames,
                         const std::vector<ImuSample>& imu, const std::vector<ImuState>& truth,
                         const std::function<void(const Progress&)>& progress, RunResult& result) {
  const config::Config& config = result.config;
  result.T_i_c = rig.T_i_c;
  if (frames.size() < 2) {
    throw Error("the run has " + std::to_string(frames.size()) + " camera frames; at least 2 are needed");
  }
  const std::string& mode = config.filter.init.mode;
  if (mode != "self" && mode != "groundtruth") {
    throw Error("filter.init.mode '" + mode + "' is not known; known: self, groundtruth");
  }
  const bool self_init = mode == "self";
  const bool has_gt = !truth.empty();
  if (!self_init && truth.size() != frames.size()) {
    throw Error("runFilterOverFrames: one ground truth per frame needed (init mode groundtruth)");
  }
  if (has_gt && truth.size() != frames.size()) {
    throw Error("runFilterOverFrames: one ground truth per frame needed (or none, init mode self)");
  }
  result.has_ground_truth = has_gt;
  const TimestampNs t0 = frames.front().t_ns;
  // The sample at or before t0 drives the first interval.
  auto next =
      std::upper_bound(imu.begin(), imu.end(), t0, [](TimestampNs t, const ImuSample& s) { return t < s.t_ns; });
  if (next == imu.begin()) { throw Error("the IMU starts after the first camera frame; no sample at or before t0"); }
  ImuSample held = *(next - 1);

  // 2. The initial state: from the sensors of a short window (self), or from
  // the ground truth of the first frame. The IMU-only reference starts there too.
  std::size_t first = 0;  // the filter's first frame
  filter::InitialState init;
  result.self_init.reset();
  if (self_init) {
    first = selfInitFrame(frames, config.filter.init.window_s);
    const auto window_end = std::upper_bound(next, imu.end(), frames[first].t_ns,
                                             [](TimestampNs t, const ImuSample& s) { return t < s.t_ns; });
    const filter::InitWindow window{std::span<const FrameObservations>(frames.data(), first + 1), held,
                                    std::span<const ImuSample>(next, window_end)};
    result.self_init = filter::selfInitialize(config.filter, rig, window);
    init = result.self_init->state;
    if (window_end != next) held = *(window_end - 1);
    next = window_end;
  } else {
    init = truth.front();
  }
  result.first_filter_frame = static_cast<int>(first);
  imu::KinematicState dead_reckoning{init.T_w_i.p, init.v_w, init.T_w_i.q};
  const Eigen::Vector3d g_w = imu::gravityWorld(config.filter.imu);
  // Evaluation only: a self-initialised world is put on the ground truth's by
  // its first pose (position and yaw); the filter never sees this.
  const bool align = self_init && has_gt;
  const Pose A = align ? eval::firstPoseAlignment(init.T_w_i, truth[first].T_w_i) : Pose{};
  const auto aligned = [&](const Pose& T) { return align ? A * T : T; };

  const int total = static_cast<int>(frames.size());
  result.frames.clear();
  result.frames.reserve(frames.size());
  const Clock::time_point t_start = Clock::now();
  double filter_s = 0;
  filter::VioFilter vio(config.filter, rig);
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();

  TimestampNs t_prev = frames[first].t_ns;
  for (int k = 0; k < total; ++k) {
    const std::size_t uk = static_cast<std::size_t>(k);
    const FrameObservations& frame = frames[uk];
    FrameRecord rec;
    rec.t_ns = frame.t_ns;
    // 3. Filter step, timed alone.
    const Clock::time_point t_step = Clock::now();
    if (uk < first) {
      rec.report.t_ns = frame.t_ns;
      rec.report.kind = filter::UpdateKind::kInitialising;
      rec.report.features_in_frame = static_cast<int>(frame.features.size());
      rec.report.note = "initialising: sensor data for the start at frame " + std::to_string(first) +
                        " (pose and velocity here: that start's)";
    } else if (uk == first) {
      if (self_init) {
        vio.initialize(init, result.self_init->covariance, frame, held);
        rec.report.note = result.self_init->summary;
      } else {
        vio.initialize(init, frame, held);
      }
      rec.report.t_ns = frame.t_ns;
      rec.report.kind = filter::UpdateKind::kInitialized;
      rec.report.features_in_frame = static_cast<int>(frame.features.size());
    } else {
      // Samples in (t_prev, t_k].
      const auto from = next;
      next =
          std::upper_bound(from, imu.end(), frame.t_ns, [](TimestampNs t, const ImuSample& s) { return t < s.t_ns; });
      const std::span<const ImuSample> samples(from, next);
      rec.report = vio.processFrame(frame, samples);
      // The same integrator and sample convention as the filter's prediction.
      dead_reckoning = imu::propagate(dead_reckoning, init.ba, init.bg, held, samples, t_prev, frame.t_ns, g_w,
                                      config.filter.imu.zero_order_hold);
      if (!samples.empty()) held = samples.back();
    }
    filter_s += std::chrono::duration<double>(Clock::now() - t_step).count();
    if (uk >= first) t_prev = frame.t_ns;

    // 4. Record against the ground truth.
    const bool started = uk >= first;
    const filter::WindowState& x = vio.state();
    rec.T_w_i_est = aligned(started ? x.pose1() : init.T_w_i);
    rec.T_w_c_est = aligned(started ? vio.cameraPose() : init.T_w_i * rig.T_i_c);
    rec.T_w_i_imu_only = aligned(Pose{dead_reckoning.q_w_i, dead_reckoning.p_w});
    rec.T_w_c_imu_only = rec.T_w_i_imu_only * rig.T_i_c;
    rec.v_w_est = started ? x.v_w : init.v_w;
    if (align) rec.v_w_est = A.q * rec.v_w_est;
    rec.speed_est_mps = rec.v_w_est.norm();
    rec.ba_est = started ? x.ba : init.ba;
    rec.bg_est = started ? x.bg : init.bg;
    rec.camera_height_est_m = started ? x.camera_height_m : config.filter.vehicle.camera_height_m;
    rec.camera_height_sigma_m = started ? std::sqrt(vio.covariance()(filter::idx::kH, filter::idx::kH))
                                        : config.filter.vehicle.camera_height_sigma_m;
    if (has_gt) {
      const ImuState& gt = truth[uk];
      rec.T_w_i_gt = gt.T_w_i;
      rec.T_w_c_gt = gt.T_w_i * rig.T_i_c;
      rec.v_w_gt = gt.v_w;
      rec.speed_gt_mps = gt.v_w.norm();
      rec.speed_err_mps = rec.speed_est_mps - rec.speed_gt_mps;
      rec.pos_err_m = (rec.T_w_i_est.p - rec.T_w_i_gt.p).norm();
      const Eigen::Matrix<double, 6, 6> C = poseCovariance(vio.covariance());
      rec.nees_pose = !started ? nan
                               : eval::poseNees(rec.T_w_i_est, rec.T_w_i_gt,
                                                align ? rotatedPoseCovariance(C, A.q.toRotationMatrix()) : C);
    } else {
      rec.T_w_i_gt = rec.T_w_i_est;  // no ground truth: the columns are empty, the poses unused
      rec.T_w_c_gt = rec.T_w_c_est;
      rec.speed_gt_mps = rec.speed_err_mps = rec.pos_err_m = rec.nees_pose = nan;
    }
    result.frames.push_back(std::move(rec));
    if (progress) progress({k + 1, total, secondsSince(t_start)});
  }

  // 5. Metrics and timing.
  result.metrics = computeMetrics(result.frames, has_gt);
  result.wall_time_s = filter_s;
  result.ms_per_frame = 1000.0 * filter_s / total;
  result.realtime_factor =
      filter_s > 0 ? result.metrics.duration_s / filter_s : std::numeric_limits<double>::infinity();
}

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
