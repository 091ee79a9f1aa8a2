// Faults of a live stream fed to the facade on the simulated drive (features
// through addFeatures): each gives its documented status and reason, a result
// for every frame given, no NaN, and an error within a measured bound of the
// clean stream's.
//
// The bound: RMS speed error at most 0.10 m/s above the clean run's, RMS
// position error at most 3x the clean run's. Measured before the
// non-holonomic rows (seed 3, 609 frames, 61 s; ground-truth start): clean
// 3.40 m / 0.318 m/s; swapped IMU 3.17 / 0.312; 0.5 s IMU gap 3.47 / 0.274;
// every fifth frame lost 4.74 / 0.274; ten in a row lost 2.59 / 0.283; a
// frame without features 3.43 / 0.319; the first frame dropped (IMU after it)
// 7.54 / 0.368. With them (the default) the clean run is 5.47 m / 0.344 m/s
// on this seed (the simulator's 10 runs: 1.48 -> 1.14 % drift). Over 61 s the
// position error is mostly the drive's scale drift, which any change of the
// input (even starting one frame later) moves by metres; the speed error is
// steadier. A 20 ms camera-IMU offset left uncorrected costs both
// (TimeOffsetFromTheConfig).

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "fcvio/core/error.hpp"
#include "stream_harness.hpp"

namespace fcvio::odometry::test {
namespace {

double cleanError() {
  static const double e = [] {
    const Stream s = cleanStream();
    return trajectoryError(runStream(s), s);
  }();
  return e;
}

double cleanSpeedError() {
  static const double e = [] {
    const Stream s = cleanStream();
    return speedError(runStream(s), s);
  }();
  return e;
}

bool withinBound(const std::vector<Result>& r, const Stream& s) {
  const double e = trajectoryError(r, s), v = speedError(r, s);
  std::printf("error %.3f m, speed %.3f m/s (clean %.3f m, %.3f m/s)\n", e, v, cleanError(), cleanSpeedError());
  return v <= cleanSpeedError() + 0.10 && e <= 3.0 * cleanError();
}

void expectSamePoses(const std::vector<Result>& a, const std::vector<Result>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].status, b[k].status) << k;
    EXPECT_EQ(a[k].T_w_i.p, b[k].T_w_i.p) << k;
    EXPECT_EQ(a[k].T_w_i.q.coeffs(), b[k].T_w_i.q.coeffs()) << k;
    EXPECT_EQ(a[k].pose_covariance, b[k].pose_covariance) << k;
  }
}

TimestampNs frameTime(std::size_t k) { return drive().data.frames[k].t_ns; }

// Self-initialised (the default), then from the ground truth (every other test).
TEST(StreamFaults, CleanStreamTracks) {
  Stream s = cleanStream();
  s.groundtruth_start = false;
  const std::vector<Result> self = runStream(s);
  expectEveryFrame(self, s.frames.size());
  EXPECT_EQ(countStatus(self, Status::kInitialising), 3);  // 0.3 s at 10 Hz
  EXPECT_EQ(self[3].report.kind, filter::UpdateKind::kInitialized);
  EXPECT_EQ(countStatus(self, Status::kDropped), 0);
  EXPECT_EQ(countStatus(self, Status::kLost), 0);
  const std::vector<Result> r = runStream(cleanStream());
  expectEveryFrame(r, s.frames.size());
  EXPECT_EQ(countStatus(r, Status::kInitialising), 0);
  EXPECT_EQ(countStatus(r, Status::kLost), 0);
  std::printf("clean: RMS position error %.3f m over %zu frames (self-initialised %.3f m)\n", cleanError(), r.size(),
              trajectoryError(self, s));
  EXPECT_LT(cleanError(), 7.0);
}

// Frames arriving up to 0.5 s before the IMU at their time wait for it
// (stream.max_latency_s 1 s): the results are those of the clean stream, bit for bit.
TEST(StreamFaults, FramesBeforeTheirImuWait) {
  Stream s = cleanStream();
  s.frame_lead_ns = secondsToNs(0.5);
  const std::vector<Result> r = runStream(s);
  expectEveryFrame(r, s.frames.size());
  expectSamePoses(r, runStream(cleanStream()));
}

// Duplicated IMU samples are dropped and counted: the clean results exactly.
TEST(StreamFaults, DuplicatedImuSamplesAreDropped) {
  Stream s = cleanStream();
  std::vector<ImuSample> imu;
  int duplicates = 0;
  for (std::size_t i = 0; i < s.imu.size(); ++i) {
    imu.push_back(s.imu[i]);
    if (i % 7 == 3) {
      imu.push_back(s.imu[i]);
      ++duplicates;
    }
  }
  s.imu = imu;
  Odometry odo(drive().config);
  for (const ImuSample& x : s.imu) odo.addImu(x);
  EXPECT_EQ(odo.stats().imu_duplicate, static_cast<std::uint64_t>(duplicates));
  const std::vector<Result> r = runStream(s);
  expectEveryFrame(r, s.frames.size());
  expectSamePoses(r, runStream(cleanStream()));
}

// Swapped neighbours: the later-stamped one comes first, the other is out of
// order and dropped (counted).
TEST(StreamFaults, SwappedImuSamplesAreDropped) {
  Stream s = cleanStream();
  int swaps = 0;
  for (std::size_t i = 10; i + 1 < s.imu.size(); i += 50, ++swaps) std::swap(s.imu[i], s.imu[i + 1]);
  Odometry odo(drive().config);
  for (const ImuSample& x : s.imu) odo.addImu(x);
  EXPECT_EQ(odo.stats().imu_out_of_order, static_cast<std::uint64_t>(swaps));
  const std::vector<Result> r = runStream(s);
  expectEveryFrame(r, s.frames.size());
  EXPECT_TRUE(withinBound(r, s));
}

// A 0.5 s IMU gap at 20 s (over stream.max_imu_gap_s 0.25 s): the frames over
// it coast with the reason (6 frames).
TEST(StreamFaults, ImuGapCoasts) {
  Stream s = cleanStream();
  const TimestampNs a = frameTime(0) + secondsToNs(20.05), b = a + secondsToNs(0.5);
  std::erase_if(s.imu, [&](const ImuSample& x) { return x.t_ns > a && x.t_ns <= b; });
  const std::vector<Result> r = runStream(s);
  expectEveryFrame(r, s.frames.size());
  int gap_frames = 0;
  for (const Result& x : r) {
    if (x.reason.find("IMU gap") == std::string::npos) continue;
    ++gap_frames;
    EXPECT_EQ(x.status, Status::kCoasting);
    EXPECT_GT(x.t_imu_ns, a);
    EXPECT_LE(x.t_imu_ns, b + secondsToNs(0.1));
  }
  EXPECT_GE(gap_frames, 5);
  EXPECT_LE(gap_frames, 6);
  EXPECT_TRUE(withinBound(r, s));
}

// Camera frames lost before they reach the facade: every fifth, or ten in a
// row: a result for each frame given.
TEST(StreamFaults, DroppedCameraFrames) {
  for (const bool run_of_ten : {false, true}) {
    const Stream clean = cleanStream();
    Stream s;
    s.imu = clean.imu;
    for (std::size_t k = 0; k < clean.frames.size(); ++k) {
      const bool lost = run_of_ten ? (k >= 200 && k < 210) : (k % 5 == 4);
      if (lost) continue;
      s.frames.push_back(clean.frames[k]);
      s.drive_frame.push_back(k);
    }
    const std::vector<Result> r = runStream(s);
    expectEveryFrame(r, s.frames.size());
    EXPECT_EQ(countStatus(r, Status::kDropped), 0);
    EXPECT_TRUE(withinBound(r, s)) << (run_of_ten ? "ten frames lost" : "every fifth frame lost");
  }
}

// A frame without features coasts (the filter's reason); the next ones recover.
TEST(StreamFaults, FrameWithoutFeaturesCoasts) {
  Stream s = cleanStream();
  s.frames[100].features.clear();
  const std::vector<Result> r = runStream(s);
  expectEveryFrame(r, s.frames.size());
  EXPECT_EQ(r[100].status, Status::kCoasting);
  EXPECT_FALSE(r[100].reason.empty());
  EXPECT_EQ(r[105].status, Status::kTracking) << r[105].reason;
  EXPECT_TRUE(withinBound(r, s));
}

// Camera stamps 20 ms early: camera.time_offset_s = 0.02 puts them back, and
// the run is the clean one exactly; without it the error leaves the bound.
TEST(StreamFaults, TimeOffsetFromTheConfig) {
  Stream s = cleanStream();
  for (FrameObservations& f : s.frames) f.t_ns -= secondsToNs(0.02);
  config::Config c = drive().config;
  c.camera.time_offset_s = 0.02;
  const std::vector<Result> r = runStream(s, c);
  expectEveryFrame(r, s.frames.size());
  expectSamePoses(r, runStream(cleanStream()));
  EXPECT_EQ(r[10].t_ns, frameTime(10) - secondsToNs(0.02));
  EXPECT_EQ(r[10].t_imu_ns, frameTime(10));
  // Left uncorrected, the offset costs position and speed (6.89 m / 0.375 m/s
  // against 5.47 m / 0.344 m/s; without the non-holonomic rows 10.48 / 0.466
  // against 3.40 / 0.318, which left the fault bound).
  const std::vector<Result> uncorrected = runStream(s);
  EXPECT_GT(trajectoryError(uncorrected, s), 1.15 * cleanError()) << "a 20 ms offset left uncorrected";
  EXPECT_GT(speedError(uncorrected, s), cleanSpeedError() + 0.01) << "a 20 ms offset left uncorrected";
}

// The IMU starts after the first frame: that frame is dropped with the reason
// and the stream goes on (a KITTI camera-2 drive starts 2.7 ms before its OXTS).
TEST(StreamFaults, FrameBeforeTheFirstImuIsDropped) {
  Stream s = cleanStream();
  const TimestampNs t0 = frameTime(0);
  std::erase_if(s.imu, [&](const ImuSample& x) { return x.t_ns < t0 + secondsToNs(0.003); });
  const std::vector<Result> r = runStream(s);
  expectEveryFrame(r, s.frames.size());
  EXPECT_EQ(r[0].status, Status::kDropped);
  EXPECT_NE(r[0].reason.find("IMU starts after"), std::string::npos) << r[0].reason;
  EXPECT_EQ(countStatus(r, Status::kDropped), 1);
  EXPECT_TRUE(withinBound(r, s));
}

// A frame stamped absurdly far ahead is refused with an error naming its time;
// nothing changes, the stream goes on as if it never came.
TEST(StreamFaults, FrameFarAheadIsAnError) {
  const Stream s = cleanStream();
  Odometry odo(drive().config);
  odo.setInitialState([](std::uint64_t k, TimestampNs) { return drive().truth[k]; });
  std::vector<Result> r;
  odo.setCallback([&r](const Result& x) { r.push_back(x); });
  std::size_t i = 0;
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    while (i < s.imu.size() && s.imu[i].t_ns <= s.frames[k].t_ns) odo.addImu(s.imu[i++]);
    odo.addFeatures(s.frames[k]);
    if (k == 200) {
      FrameObservations bad = s.frames[k];
      bad.t_ns += secondsToNs(1e6);
      try {
        odo.addFeatures(bad);
        ADD_FAILURE() << "no error";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(std::to_string(bad.t_ns)), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("stream.max_time_jump_s"), std::string::npos) << e.what();
      }
    }
  }
  while (i < s.imu.size()) odo.addImu(s.imu[i++]);
  odo.flush();
  expectEveryFrame(r, s.frames.size());
  expectSamePoses(r, runStream(cleanStream()));
}

// 3.5 s without features (a tunnel, frames 150..184): coasting, lost once
// stream.lost_after_s (2 s) has passed since the last update (frame 149),
// until the window has three frames with features again.
TEST(StreamFaults, LongBlackoutIsLostThenRecovers) {
  Stream s = cleanStream();
  for (std::size_t k = 150; k < 185; ++k) s.frames[k].features.clear();
  const std::vector<Result> r = runStream(s);
  expectEveryFrame(r, s.frames.size());
  ASSERT_EQ(r[149].status, Status::kTracking);
  EXPECT_EQ(r[160].status, Status::kCoasting);
  EXPECT_EQ(r[169].status, Status::kCoasting);  // 2.0 s: not over the bound yet
  for (std::size_t k = 170; k < 185; ++k) {
    EXPECT_EQ(r[k].status, Status::kLost) << k;
    EXPECT_NE(r[k].reason.find("stream.lost_after_s"), std::string::npos) << r[k].reason;
  }
  int lost = countStatus(r, Status::kLost);
  EXPECT_GE(lost, 15);
  EXPECT_LE(lost, 17);  // the two frames after it refill the window
  EXPECT_EQ(r[190].status, Status::kTracking) << r[190].reason;
  EXPECT_TRUE(withinBound(r, s));
}

// A frame given again after a later one was processed is dropped with the
// reason, and still gets its result (the one result that comes out of time order).
TEST(StreamFaults, RepeatedFrameIsDropped) {
  const Stream s = cleanStream();
  Odometry odo(drive().config);
  odo.setInitialState([](std::uint64_t k, TimestampNs) { return drive().truth[k]; });
  std::size_t i = 0;
  for (std::size_t k = 0; k < 60; ++k) {
    while (i < s.imu.size() && s.imu[i].t_ns <= s.frames[k].t_ns) odo.addImu(s.imu[i++]);
    odo.addFeatures(s.frames[k]);
    if (k == 51) odo.addFeatures(s.frames[50]);
  }
  odo.flush();
  std::vector<Result> r;
  while (std::optional<Result> x = odo.poll()) r.push_back(*x);
  ASSERT_EQ(r.size(), 61u);
  EXPECT_EQ(r[52].index, 52u);
  EXPECT_EQ(r[52].status, Status::kDropped);
  EXPECT_EQ(r[52].t_ns, s.frames[50].t_ns);
  EXPECT_NE(r[52].reason.find("at or before the last processed frame"), std::string::npos) << r[52].reason;
  EXPECT_EQ(odo.stats().frames_dropped, 1u);
  EXPECT_EQ(countStatus(r, Status::kDropped), 1);
}

// The IMU stops at 30 s while the frames go on: each frame waits
// stream.max_latency_s (1 s) of frame time, then runs on the IMU so far: it
// coasts for the gap, lost after 2 s; a result for every frame, all finite.
TEST(StreamFaults, ImuStopsFramesGoOn) {
  Stream s = cleanStream();
  const TimestampNs stop = frameTime(0) + secondsToNs(30.0);
  std::erase_if(s.imu, [&](const ImuSample& x) { return x.t_ns > stop; });
  Odometry odo(drive().config);
  odo.setInitialState([](std::uint64_t k, TimestampNs) { return drive().truth[k]; });
  std::vector<Result> r;
  odo.setCallback([&r](const Result& x) { r.push_back(x); });
  std::size_t i = 0;
  for (const FrameObservations& f : s.frames) {
    while (i < s.imu.size() && s.imu[i].t_ns <= f.t_ns) odo.addImu(s.imu[i++]);
    odo.addFeatures(f);
    // Frames over 1 s older than the newest have run (one exactly 1 s old
    // still waits): a bounded wait, at most 1.1 s at 10 Hz.
    if (!r.empty()) { EXPECT_LE(nsToSeconds(f.t_ns - r.back().t_imu_ns), 1.1 + 1e-9); }
  }
  odo.flush();
  expectEveryFrame(r, s.frames.size());
  EXPECT_GT(odo.stats().frames_not_covered, 300u);
  EXPECT_EQ(r.back().status, Status::kLost);
  EXPECT_NE(r[320].reason.find("IMU gap"), std::string::npos) << r[320].reason;
}

// A stream too short to start: flush reports every frame, initialising,
// with the reason and no estimate.
TEST(StreamFaults, StreamEndingBeforeTheStartIsReported) {
  const Stream s = cleanStream();
  Odometry odo(drive().config);
  std::size_t i = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    while (i < s.imu.size() && s.imu[i].t_ns <= s.frames[k].t_ns + secondsToNs(0.05)) odo.addImu(s.imu[i++]);
    odo.addFeatures(s.frames[k]);
  }
  EXPECT_FALSE(odo.poll().has_value());  // the window waits for the start
  odo.flush();
  for (std::uint64_t k = 0; k < 2; ++k) {
    const std::optional<Result> r = odo.poll();
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->index, k);
    EXPECT_EQ(r->status, Status::kInitialising);
    EXPECT_FALSE(r->estimated);
    EXPECT_NE(r->reason.find("ended before the filter started"), std::string::npos) << r->reason;
  }
  EXPECT_FALSE(odo.poll().has_value());
  EXPECT_FALSE(odo.started());
}

}  // namespace
}  // namespace fcvio::odometry::test
