// The facade's front-end workers (stream.frontend_workers): the image stage on
// worker threads gives the same results bit for bit as in the calling thread,
// for KLT and SIFT, whatever the arrival order; a bad image is refused in
// addImage; destroying the facade with frames in flight is clean. Synthetic
// textured images moved by known homographies, a level IMU: no shared data.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include "../frontend/synthetic_images.hpp"
#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/odometry/odometry.hpp"

namespace fcvio::odometry {
namespace {

constexpr int kWidth = 640, kHeight = 360;
constexpr int kFrames = 24;
constexpr TimestampNs kFrameNs = 100'000'000;  // 10 Hz camera
constexpr TimestampNs kImuNs = 10'000'000;     // 100 Hz IMU

/// The scene drifting and turning a little each frame.
const std::vector<cv::Mat>& images() {
  static const std::vector<cv::Mat> frames = [] {
    const cv::Mat scene = synth::texturedImage(kWidth, kHeight, 11, 1400);
    std::vector<cv::Mat> f;
    Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
    for (int k = 0; k < kFrames; ++k) {
      f.push_back(synth::warped(scene, H));
      H = synth::smallHomography(kWidth, kHeight, 0.004, 1.006, 1.5, 0.5) * H;
    }
    return f;
  }();
  return frames;
}

ImuSample levelImu(TimestampNs t) {
  ImuSample s;
  s.t_ns = t;
  s.accel_i = Eigen::Vector3d(0, 0, 9.81);
  s.gyro_i = Eigen::Vector3d(0, 0, 0.02);
  return s;
}

config::Config configFor(const std::string& frontend, int workers) {
  config::Config c = config::defaultConfig();
  c.camera.width = kWidth;
  c.camera.height = kHeight;
  c.camera.projection << 500, 0, kWidth / 2.0, 0, 0, 500, kHeight / 2.0, 0, 0, 0, 1, 0;
  c.frontend.type = frontend;
  c.stream.frontend_workers = workers;
  c.filter.road.enabled = false;
  return c;
}

/// Every frame through addImage; `frame_lead_ns`: frames arrive that long before the IMU at their time.
std::vector<Result> run(const std::string& frontend, int workers, TimestampNs frame_lead_ns = 0) {
  Odometry odo(configFor(frontend, workers));
  std::vector<Result> out;
  odo.setCallback([&out](const Result& r) { out.push_back(r); });
  TimestampNs t_imu = 0;
  for (int k = 0; k < kFrames; ++k) {
    const TimestampNs t = k * kFrameNs + 5'000'000;
    while (t_imu <= t - frame_lead_ns) {
      odo.addImu(levelImu(t_imu));
      t_imu += kImuNs;
    }
    // The caller's buffer is reused for the next frame: the facade must have copied it.
    cv::Mat buffer = images()[static_cast<std::size_t>(k)].clone();
    odo.addImage(t, buffer);
    buffer.setTo(cv::Scalar(0));
  }
  for (int j = 0; j < 5; ++j, t_imu += kImuNs) odo.addImu(levelImu(t_imu));
  odo.flush();
  return out;
}

void expectIdentical(const std::vector<Result>& a, const std::vector<Result>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].index, b[k].index) << what << " " << k;
    EXPECT_EQ(a[k].status, b[k].status) << what << " " << k;
    EXPECT_EQ(a[k].T_w_i.p, b[k].T_w_i.p) << what << " " << k;
    EXPECT_EQ(a[k].T_w_i.q.coeffs(), b[k].T_w_i.q.coeffs()) << what << " " << k;
    EXPECT_EQ(a[k].v_w, b[k].v_w) << what << " " << k;
    EXPECT_EQ(a[k].pose_covariance, b[k].pose_covariance) << what << " " << k;
    ASSERT_TRUE(a[k].tracker && b[k].tracker) << what << " " << k;
    EXPECT_EQ(a[k].tracker->reported, b[k].tracker->reported) << what << " " << k;
    EXPECT_EQ(a[k].tracker->continued, b[k].tracker->continued) << what << " " << k;
    EXPECT_EQ(a[k].report.inliers, b[k].report.inliers) << what << " " << k;
  }
}

class Workers : public ::testing::TestWithParam<std::string> {};

TEST_P(Workers, SameResultsBitForBitInFrameOrder) {
  const std::vector<Result> serial = run(GetParam(), 0);
  ASSERT_EQ(serial.size(), static_cast<std::size_t>(kFrames));
  int tracked_features = 0;
  for (std::size_t k = 0; k < serial.size(); ++k) {
    EXPECT_EQ(serial[k].index, k);
    tracked_features += serial[k].tracker->continued;
  }
  // Not vacuous: the scene is tracked from frame to frame.
  EXPECT_GT(tracked_features, 50 * (kFrames - 1));
  for (const int workers : {1, 3}) {
    const std::vector<Result> pipelined = run(GetParam(), workers);
    for (std::size_t k = 0; k < pipelined.size(); ++k) EXPECT_EQ(pipelined[k].index, k);
    expectIdentical(serial, pipelined, "workers " + std::to_string(workers));
  }
  // Frames 0.25 s ahead of their IMU wait, on workers or not.
  expectIdentical(run(GetParam(), 0, 250'000'000), run(GetParam(), 2, 250'000'000), "frames ahead of the IMU");
}

INSTANTIATE_TEST_SUITE_P(Frontends, Workers, ::testing::Values("klt", "sift"));

TEST(StreamWorkers, BadImageIsRefusedInAddImageAndNotCounted) {
  for (const int workers : {0, 2}) {
    Odometry odo(configFor("klt", workers));
    odo.addImu(levelImu(0));
    odo.addImage(1'000'000, images()[0]);
    EXPECT_THROW(odo.addImage(2'000'000, cv::Mat(kHeight, kWidth + 1, CV_8U, cv::Scalar(0))), Error);
    EXPECT_THROW(odo.addImage(3'000'000, cv::Mat()), Error);
    EXPECT_THROW(odo.addImage(4'000'000, cv::Mat(kHeight, kWidth, CV_32F, cv::Scalar(0))), Error);
    EXPECT_EQ(odo.stats().frames_given, 1u);
    odo.addImage(kFrameNs, images()[1]);
    odo.addImu(levelImu(kFrameNs + 1));
    odo.flush();
    int results = 0;
    while (odo.poll()) ++results;
    EXPECT_EQ(results, 2);
  }
}

// A caller that polls between frames gets each result once its worker is done,
// without giving anything more (a live stream whose IMU comes slowly).
TEST(StreamWorkers, PollGivesTheResultOnceTheImageStageIsDone) {
  config::Config c = configFor("sift", 1);
  c.filter.init.mode = "groundtruth";
  Odometry odo(c);
  odo.setInitialState([](std::uint64_t, TimestampNs) { return ImuState{}; });
  for (int k = 0; k < 3; ++k) {
    const TimestampNs t = k * kFrameNs + 5'000'000;
    for (TimestampNs s = k * kFrameNs; s <= t + kImuNs; s += kImuNs) odo.addImu(levelImu(s));
    odo.addImage(t, images()[static_cast<std::size_t>(k)]);
    std::optional<Result> r;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!(r = odo.poll()) && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_TRUE(r.has_value()) << "frame " << k << ": no result from poll()";
    EXPECT_EQ(r->index, static_cast<std::uint64_t>(k));
    EXPECT_NE(r->status, Status::kDropped) << r->reason;
  }
}

TEST(StreamWorkers, DestroyedWithFramesInFlight) {
  // No flush: the destructor waits for the workers before the tracker goes (ASan checks the rest).
  for (const std::string frontend : {"klt", "sift"}) {
    Odometry odo(configFor(frontend, 3));
    for (int k = 0; k < 6; ++k) odo.addImage(k * kFrameNs, images()[static_cast<std::size_t>(k)]);
    EXPECT_EQ(odo.stats().frames_given, 6u);
  }
}

}  // namespace
}  // namespace fcvio::odometry
