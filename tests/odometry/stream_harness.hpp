#pragma once
// Feeds the streaming facade (odometry/odometry.hpp) from a simulated drive in
// a chosen arrival order, and measures what came out: a result for every
// frame given, none with NaN, the trajectory error against the ground truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/eval/first_pose.hpp"
#include "fcvio/odometry/odometry.hpp"
#include "fcvio/runner/run.hpp"
#include "fcvio/sim/simulator.hpp"

namespace fcvio::odometry::test {

/// The default simulated drive (61 s, 10 Hz camera, 100 Hz IMU), seed 3,
/// simulated once for every test.
struct Drive {
  config::Config config;
  sim::SimulatedDataset data;
  std::vector<ImuState> truth;  ///< at each frame
};
inline const Drive& drive() {
  static const Drive d = [] {
    Drive x;
    x.config = config::defaultConfig();
    // The bounds of test_stream_faults.cpp were measured without the road
    // rows, and the faults are the facade's, not the rows': with them the
    // clean run's error is 6.38 m (seed 3, true start) and a 20 ms offset
    // left uncorrected stays within the bound.
    x.config.filter.road.rows = false;
    // Nor with the moving-object check over eight frames (filter/track_history.hpp):
    // this seed's clean run is one it costs (RMS error 5.47 -> 9.74 m, while a
    // 20 ms offset left uncorrected gave 2.59 m), though over the simulator's
    // ten default seeds it gains (final drift 1.80 -> 1.72 %).
    x.config.filter.measurement.history_frames = 0;
    runner::applySeed(x.config, 3);
    const filter::Rig rig = x.config.camera.toRig();
    x.data = sim::simulate(x.config.sim, rig.camera, rig.T_i_c);
    x.truth = runner::simulatedFrameTruth(x.data);
    return x;
  }();
  return d;
}

/// A stream: the frames to give (with the drive frame each one is), the IMU,
/// and how far (IMU clock) a frame arrives ahead of the IMU at its time.
struct Stream {
  std::vector<FrameObservations> frames;
  std::vector<std::size_t> drive_frame;  ///< parallel to frames
  std::vector<ImuSample> imu;
  TimestampNs frame_lead_ns = 0;
  /// Start from the ground truth (Odometry::setInitialState), so that the
  /// error measures the faults and not the self-initialisation's speed guess
  /// (3 m/s off on this drive: 16 m RMS from it alone).
  bool groundtruth_start = true;
};
inline Stream cleanStream() {
  const Drive& d = drive();
  Stream s{d.data.frames, {}, d.data.imu, 0, true};
  for (std::size_t k = 0; k < s.frames.size(); ++k) s.drive_frame.push_back(k);
  return s;
}

/// Gives the stream in arrival order (IMU at its time, frame k at
/// t_k + time_offset - lead, IMU first on ties), then flushes.
inline std::vector<Result> runStream(const Stream& s, const config::Config& config = drive().config) {
  Odometry odo(config);
  if (s.groundtruth_start) {
    odo.setInitialState([&s](std::uint64_t k, TimestampNs) { return drive().truth[s.drive_frame[k]]; });
  }
  std::vector<Result> out;
  odo.setCallback([&out](const Result& r) { out.push_back(r); });
  const TimestampNs offset = secondsToNs(config.camera.time_offset_s);
  std::size_t i = 0;
  for (const FrameObservations& f : s.frames) {
    const TimestampNs arrival = f.t_ns + offset - s.frame_lead_ns;
    while (i < s.imu.size() && s.imu[i].t_ns <= arrival) odo.addImu(s.imu[i++]);
    odo.addFeatures(f);
  }
  while (i < s.imu.size()) odo.addImu(s.imu[i++]);
  odo.flush();
  return out;
}

/// One result per frame given, in order, finite, with a reason wherever the
/// status is not plain tracking.
inline void expectEveryFrame(const std::vector<Result>& results, std::size_t given) {
  ASSERT_EQ(results.size(), given);
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Result& r = results[k];
    EXPECT_EQ(r.index, k);
    if (k > 0) { EXPECT_GT(r.t_imu_ns, results[k - 1].t_imu_ns); }
    EXPECT_TRUE(r.T_w_i.p.allFinite() && r.T_w_i.q.coeffs().allFinite() && r.v_w.allFinite()) << k;
    EXPECT_TRUE(r.pose_covariance.allFinite() && r.T_w_c.p.allFinite()) << k;
    if (r.status != Status::kTracking && r.status != Status::kStandstill) {
      EXPECT_FALSE(r.reason.empty()) << k << " " << toString(r.status);
    }
  }
}

/// RMS position error, m, of the estimated frames against the ground truth,
/// the estimate's first pose aligned to the truth's (position and yaw: the
/// gauges a self-initialised filter sets freely).
inline double trajectoryError(const std::vector<Result>& results, const Stream& s) {
  const Drive& d = drive();
  const auto start = std::find_if(results.begin(), results.end(),
                                  [](const Result& r) { return r.report.kind == filter::UpdateKind::kInitialized; });
  if (start == results.end()) return std::numeric_limits<double>::infinity();
  const Pose A = eval::firstPoseAlignment(start->T_w_i, d.truth[s.drive_frame[start->index]].T_w_i);
  double sum = 0;
  int n = 0;
  for (const Result& r : results) {
    if (!r.estimated) continue;
    sum += ((A * r.T_w_i).p - d.truth[s.drive_frame[r.index]].T_w_i.p).squaredNorm();
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : std::numeric_limits<double>::infinity();
}

/// RMS speed error, m/s, of the estimated frames: how well the scale is held,
/// which the faults act on; less chaotic over a long drive than the position.
inline double speedError(const std::vector<Result>& results, const Stream& s) {
  double sum = 0;
  int n = 0;
  for (const Result& r : results) {
    if (!r.estimated) continue;
    const double e = r.v_w.norm() - drive().truth[s.drive_frame[r.index]].v_w.norm();
    sum += e * e;
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : std::numeric_limits<double>::infinity();
}

inline int countStatus(const std::vector<Result>& results, Status status) {
  return static_cast<int>(
      std::count_if(results.begin(), results.end(), [&](const Result& r) { return r.status == status; }));
}

}  // namespace fcvio::odometry::test
