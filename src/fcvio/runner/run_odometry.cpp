// runOdometry: a run through the streaming facade (odometry/odometry.hpp), the
// path a library user takes, with the records and the evaluation around it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "fcvio/core/error.hpp"
#include "fcvio/eval/first_pose.hpp"
#include "fcvio/eval/metrics.hpp"
#include "fcvio/imu/propagation.hpp"
#include "fcvio/odometry/odometry.hpp"
#include "fcvio/runner/run.hpp"

namespace fcvio::runner {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// [dp1; dth1] covariance of a trajectory moved by a rotation about world z
/// (the first-pose alignment): dp rotates, dth (body frame) does not.
Eigen::Matrix<double, 6, 6> rotatedPoseCovariance(const Eigen::Matrix<double, 6, 6>& C, const Eigen::Matrix3d& R) {
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
  J.topLeftCorner<3, 3>() = R;
  return J * C * J.transpose();
}

auto firstAfter(const std::vector<ImuSample>& imu, TimestampNs t) {
  return std::upper_bound(imu.begin(), imu.end(), t, [](TimestampNs a, const ImuSample& s) { return a < s.t_ns; });
}

/// Feeds the facade in arrival order: before frame k every IMU sample up to
/// the first at or after it (so the frame runs at once), the rest at the end.
std::vector<odometry::Result> feedOdometry(odometry::Odometry& odo, const FrameFeed& feed,
                                           const std::vector<ImuSample>& imu, TimestampNs offset_ns,
                                           const std::function<void(const Progress&)>& progress) {
  std::vector<odometry::Result> results;
  results.reserve(feed.times.size());
  const int total = static_cast<int>(feed.times.size());
  const Clock::time_point t_start = Clock::now();
  odo.setCallback([&](const odometry::Result& r) {
    results.push_back(r);
    if (progress) progress({static_cast<int>(results.size()), total, secondsSince(t_start)});
  });
  std::size_t next = 0;
  for (std::size_t k = 0; k < feed.times.size(); ++k) {
    const TimestampNs t = feed.times[k] + offset_ns;
    while (next < imu.size() && (next == 0 || imu[next - 1].t_ns < t)) odo.addImu(imu[next++]);
    feed.add(odo, k);
  }
  while (next < imu.size()) odo.addImu(imu[next++]);
  odo.flush();
  return results;
}

}  // namespace

void runFilterOverFrames(const filter::Rig& rig, const std::vector<FrameObservations>& frames,
                         const std::vector<ImuSample>& imu, const std::vector<ImuState>& truth,
                         const std::function<void(const Progress&)>& progress, RunResult& result) {
  FrameFeed feed;
  feed.times.reserve(frames.size());
  for (const FrameObservations& f : frames) feed.times.push_back(f.t_ns);
  feed.add = [&frames](odometry::Odometry& odo, std::size_t k) { odo.addFeatures(frames[k]); };
  runOdometry(rig, feed, imu, truth, progress, result);
}

std::vector<odometry::Result> runOdometry(const filter::Rig& rig, const FrameFeed& feed,
                                          const std::vector<ImuSample>& imu, const std::vector<ImuState>& truth,
                                          const std::function<void(const Progress&)>& progress, RunResult& result) {
  const config::Config& config = result.config;
  result.T_i_c = rig.T_i_c;
  const std::size_t n = feed.times.size();
  if (n < 2) throw Error("the run has " + std::to_string(n) + " camera frames; at least 2 are needed");
  const bool self_init = config.filter.init.mode == "self";
  const bool has_gt = !truth.empty();
  if (!self_init && truth.size() != n) {
    throw Error("runOdometry: one ground truth per frame needed (init mode groundtruth)");
  }
  if (has_gt && truth.size() != n) {
    throw Error("runOdometry: one ground truth per frame needed (or none, init mode self)");
  }
  if (self_init && n < 3) {
    throw Error("self-initialisation needs at least 3 camera frames, the run has " + std::to_string(n) +
                " (use --init groundtruth)");
  }
  if (imu.empty()) throw Error("the run has no IMU samples");
  result.has_ground_truth = has_gt;

  // 1. The facade does the filtering (and, with images, the tracking).
  odometry::Odometry odo(config, rig, feed.distortion);
  if (!self_init) odo.setInitialState([&truth](std::uint64_t k, TimestampNs) { return truth[k]; });
  const TimestampNs offset_ns = secondsToNs(config.camera.time_offset_s);
  std::vector<odometry::Result> results = feedOdometry(odo, feed, imu, offset_ns, progress);
  result.self_init = odo.selfInit();

  // 2. The start: the frame the filter started at, and its state.
  std::vector<const odometry::Result*> used;  // every frame but the dropped ones
  for (const odometry::Result& r : results) {
    if (r.status != odometry::Status::kDropped) {
      used.push_back(&r);
    } else if (result.recording) {
      result.recording->warnings.push_back("frame " + std::to_string(r.index) + " at t = " + std::to_string(r.t_ns) +
                                           " ns dropped: " + r.reason);
    }
  }
  const auto started = std::find_if(used.begin(), used.end(), [](const odometry::Result* r) {
    return r->report.kind == filter::UpdateKind::kInitialized;
  });
  if (started == used.end()) throw Error("the filter did not start: every frame was dropped or initialising");
  const std::size_t first = static_cast<std::size_t>(started - used.begin());
  result.first_filter_frame = static_cast<int>(first);
  const ImuState init = self_init ? result.self_init->state : truth[used[first]->index];

  // 3. The records, beside an IMU-only dead reckoning from the same start and
  // biases over the same IMU, with the filter's integrator and sample convention.
  imu::KinematicState dead_reckoning{init.T_w_i.p, init.v_w, init.T_w_i.q};
  const Eigen::Vector3d g_w = imu::gravityWorld(config.filter.imu);
  // Evaluation only: a self-initialised world is put on the ground truth's by
  // its first pose (position and yaw); the filter never sees this.
  const bool align = self_init && has_gt;
  const Pose A = align ? eval::firstPoseAlignment(init.T_w_i, truth[used[first]->index].T_w_i) : Pose{};
  const auto aligned = [&](const Pose& T) { return align ? A * T : T; };
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  TimestampNs t_prev = used[first]->t_imu_ns;
  ImuSample held = *(firstAfter(imu, t_prev) - 1);  // exists: the facade started there
  double filter_s = 0;
  result.frames.clear();
  result.frames.reserve(used.size());
  for (std::size_t k = 0; k < used.size(); ++k) {
    const odometry::Result& r = *used[k];
    filter_s += r.filter_s;
    if (k > first) {
      const auto from = firstAfter(imu, t_prev), to = firstAfter(imu, r.t_imu_ns);
      const std::span<const ImuSample> samples(from, to);
      dead_reckoning = imu::propagate(dead_reckoning, init.ba, init.bg, held, samples, t_prev, r.t_imu_ns, g_w,
                                      config.filter.imu.zero_order_hold);
      if (!samples.empty()) held = samples.back();
      t_prev = r.t_imu_ns;
    }
    FrameRecord rec;
    rec.t_ns = r.t_ns;
    rec.report = r.report;
    rec.T_w_i_est = aligned(r.T_w_i);
    rec.T_w_c_est = aligned(r.T_w_c);
    rec.T_w_i_imu_only = aligned(Pose{dead_reckoning.q_w_i, dead_reckoning.p_w});
    rec.T_w_c_imu_only = rec.T_w_i_imu_only * rig.T_i_c;
    rec.v_w_est = align ? A.q * r.v_w : r.v_w;
    rec.speed_est_mps = rec.v_w_est.norm();
    rec.ba_est = r.ba;
    rec.bg_est = r.bg;
    rec.camera_height_est_m = r.camera_height_m;
    rec.camera_height_sigma_m = r.camera_height_sigma_m;
    if (has_gt) {
      const ImuState& gt = truth[r.index];
      rec.T_w_i_gt = gt.T_w_i;
      rec.T_w_c_gt = gt.T_w_i * rig.T_i_c;
      rec.v_w_gt = gt.v_w;
      rec.speed_gt_mps = gt.v_w.norm();
      rec.speed_err_mps = rec.speed_est_mps - rec.speed_gt_mps;
      rec.pos_err_m = (rec.T_w_i_est.p - rec.T_w_i_gt.p).norm();
      const Eigen::Matrix<double, 6, 6>& C = r.pose_covariance;
      rec.nees_pose = k < first ? nan
                                : eval::poseNees(rec.T_w_i_est, rec.T_w_i_gt,
                                                 align ? rotatedPoseCovariance(C, A.q.toRotationMatrix()) : C);
    } else {
      rec.T_w_i_gt = rec.T_w_i_est;  // no ground truth: the columns are empty, the poses unused
      rec.T_w_c_gt = rec.T_w_c_est;
      rec.speed_gt_mps = rec.speed_err_mps = rec.pos_err_m = rec.nees_pose = nan;
    }
    result.frames.push_back(std::move(rec));
  }

  // 4. Metrics and timing (the filter alone: initialize + processFrame).
  result.metrics = computeMetrics(result.frames, has_gt);
  const int total = static_cast<int>(result.frames.size());
  result.wall_time_s = filter_s;
  result.ms_per_frame = 1000.0 * filter_s / total;
  result.realtime_factor =
      filter_s > 0 ? result.metrics.duration_s / filter_s : std::numeric_limits<double>::infinity();
  return results;
}

}  // namespace fcvio::runner
