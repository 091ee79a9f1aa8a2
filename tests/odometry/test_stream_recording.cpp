// The streaming facade on real recordings (skipped without ../shared/data):
// EuRoC V1_01_easy excerpt images through addImage (KLT), and a KITTI drive
// whose first camera-2 frame comes before its first OXTS packet.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fcvio/config/config.hpp"
#include "fcvio/datasets/euroc.hpp"
#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/odometry/odometry.hpp"
#include "fcvio/runner/image_frames.hpp"
#include "fcvio/runner/run_recording.hpp"

namespace fcvio::odometry {
namespace {

const std::filesystem::path kData = FCVIO_SHARED_DATA;
const std::filesystem::path kEuroc = kData / "euroc" / "V1_01_easy_excerpt";

const datasets::Recording& euroc() {
  static const datasets::Recording rec = [] {
    datasets::EurocOptions o;
    o.path = kEuroc.string();
    return datasets::loadEuroc(o);
  }();
  return rec;
}

struct Feed {
  TimestampNs frame_lead_ns = 0;               ///< a frame arrives this long before the IMU at its time
  bool colour = false;                         ///< images as BGR
  bool duplicate_imu = false;                  ///< every sample given twice
  TimestampNs gap_from_ns = 0, gap_to_ns = 0;  ///< IMU samples in (from, to] never arrive
  int frontend_workers = 1;                    ///< stream.frontend_workers (the default)
};

/// Every image of the excerpt through addImage, the recording's IMU interleaved as `feed` says.
std::vector<Result> runEuroc(const Feed& feed) {
  const datasets::Recording& rec = euroc();
  config::Config c = config::defaultConfig();
  c.frontend.type = "klt";
  c.filter.road.enabled = false;  // a drone: no road and no wheels (as the runner sets for it)
  c.filter.nhc.enabled = false;
  c.stream.frontend_workers = feed.frontend_workers;
  Odometry odo(c, filter::Rig{rec.camera, rec.T_i_c}, runner::frontendCamera(rec).distortion);
  std::vector<Result> out;
  odo.setCallback([&out](const Result& r) { out.push_back(r); });
  std::size_t i = 0;
  const auto give = [&](const ImuSample& s) {
    if (s.t_ns > feed.gap_from_ns && s.t_ns <= feed.gap_to_ns) return;
    odo.addImu(s);
    if (feed.duplicate_imu) odo.addImu(s);
  };
  for (std::size_t k = 0; k < rec.frame_times.size(); ++k) {
    while (i < rec.imu.size() && rec.imu[i].t_ns <= rec.frame_times[k] - feed.frame_lead_ns) give(rec.imu[i++]);
    cv::Mat image = cv::imread(rec.image_paths[k], cv::IMREAD_GRAYSCALE);
    if (feed.colour) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
    odo.addImage(rec.frame_times[k], image);
  }
  while (i < rec.imu.size()) give(rec.imu[i++]);
  odo.flush();
  return out;
}

void expectEveryFrameFinite(const std::vector<Result>& r) {
  ASSERT_EQ(r.size(), euroc().frame_times.size());
  for (std::size_t k = 0; k < r.size(); ++k) {
    EXPECT_EQ(r[k].index, k);
    EXPECT_TRUE(r[k].T_w_i.p.allFinite() && r[k].v_w.allFinite() && r[k].pose_covariance.allFinite()) << k;
    EXPECT_NE(r[k].status, Status::kDropped) << k << ": " << r[k].reason;
    EXPECT_TRUE(r[k].tracker.has_value()) << k;
  }
}

void expectSame(const std::vector<Result>& a, const std::vector<Result>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].status, b[k].status) << k;
    EXPECT_EQ(a[k].T_w_i.p, b[k].T_w_i.p) << k;
    EXPECT_EQ(a[k].report.inliers, b[k].report.inliers) << k;
  }
}

TEST(StreamRecording, EurocImagesLateImuDuplicatesAndColourGiveTheSameRun) {
  if (!std::filesystem::exists(kEuroc)) GTEST_SKIP() << "no " << kEuroc;
  const std::vector<Result> clean = runEuroc({});
  expectEveryFrameFinite(clean);
  // The excerpt is the drone at rest: standstill updates (the CLI run: 83 of 95).
  const auto updated = std::count_if(clean.begin(), clean.end(), [](const Result& r) {
    return r.status == Status::kTracking || r.status == Status::kStandstill;
  });
  EXPECT_GE(updated, 75);
  // Frames 0.3 s ahead of their IMU wait; duplicates are dropped; BGR is made grey.
  Feed f;
  f.frame_lead_ns = secondsToNs(0.3);
  f.duplicate_imu = true;
  f.colour = true;
  const std::vector<Result> faulty = runEuroc(f);
  expectEveryFrameFinite(faulty);
  expectSame(faulty, clean);
  // The image stage in the calling thread: the same run.
  f.frontend_workers = 0;
  expectSame(runEuroc(f), clean);
}

// A 0.5 s IMU gap in the middle of the excerpt (200 Hz IMU, 20 Hz camera):
// the 10 or 11 frames over it coast, the final position moves little.
// Measured: 11 frames coasted, 0.027 m from the clean run's final position.
TEST(StreamRecording, EurocImuGapCoasts) {
  if (!std::filesystem::exists(kEuroc)) GTEST_SKIP() << "no " << kEuroc;
  const std::vector<Result> clean = runEuroc({});
  Feed f;
  f.gap_from_ns = euroc().frame_times[40];
  f.gap_to_ns = f.gap_from_ns + secondsToNs(0.5);
  const std::vector<Result> r = runEuroc(f);
  expectEveryFrameFinite(r);
  int coasted = 0;
  for (const Result& x : r) {
    if (x.reason.find("IMU gap") == std::string::npos) continue;
    ++coasted;
    EXPECT_EQ(x.status, Status::kCoasting);
  }
  EXPECT_GE(coasted, 9);
  EXPECT_LE(coasted, 11);
  const double moved = (r.back().T_w_i.p - clean.back().T_w_i.p).norm();
  std::printf("IMU gap: %d frames coasted; final position %.3f m from the clean run's\n", coasted, moved);
  EXPECT_LT(moved, 0.5);
}

// KITTI 2011_09_26_drive_0001, camera 2: its first image is 2.7 ms before the
// first OXTS packet. That frame is dropped with the reason (a warning of the
// run) and the run goes on; before the facade the run stopped with an error.
TEST(StreamRecording, KittiCamera2FirstFrameBeforeTheImuIsDropped) {
  const std::filesystem::path root = kData / "kitti_raw";
  if (!std::filesystem::exists(root / "2011_09_26" / "2011_09_26_drive_0001_sync")) GTEST_SKIP() << "no drive 0001";
  datasets::KittiRawOptions o;
  o.root = root.string();
  o.drive = "2011_09_26_drive_0001";
  o.camera = 2;
  const datasets::Recording rec = datasets::loadKittiRaw(o);
  ASSERT_LT(rec.frame_times.front(), rec.imu.front().t_ns);
  runner::RecordingRunOptions ro;
  ro.features = "sim";
  const runner::RunResult r = runner::runRecording(config::defaultConfig(), rec, ro);
  ASSERT_TRUE(r.recording.has_value());
  EXPECT_EQ(r.frames.size(), rec.frame_times.size() - 1);
  EXPECT_EQ(r.frames.front().t_ns, rec.frame_times[1]);
  const auto& w = r.recording->warnings;
  EXPECT_TRUE(std::any_of(w.begin(), w.end(), [](const std::string& s) {
    return s.find("frame 0") != std::string::npos && s.find("IMU starts after") != std::string::npos;
  }));
  EXPECT_TRUE(std::isfinite(r.metrics.ate_rmse_m));
}

}  // namespace
}  // namespace fcvio::odometry
