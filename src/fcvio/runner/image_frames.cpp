#include "fcvio/runner/image_frames.hpp"

#include <algorithm>
#include <chrono>
#include <opencv2/imgcodecs.hpp>

#include "fcvio/core/error.hpp"
#include "fcvio/odometry/imu_buffer.hpp"

namespace fcvio::runner {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

FrontendSummary summarize(const std::string& type, const ImageFrames& f) {
  // From the stats alone: a streamed run keeps no frames here.
  FrontendSummary s;
  s.type = type;
  s.frames = static_cast<int>(f.stats.size());
  if (f.stats.empty()) return s;
  double reported = 0, three_view = 0;
  for (std::size_t k = 0; k < f.stats.size(); ++k) {
    reported += f.stats[k].reported;
    if (k >= 2) three_view += f.stats[k].reported_three_view;
  }
  const double n = static_cast<double>(f.stats.size());
  s.mean_reported = reported / n;
  s.mean_three_view = f.stats.size() > 2 ? three_view / (n - 2.0) : 0.0;
  s.decode_ms_per_frame = 1000.0 * f.decode_s / n;
  s.track_ms_per_frame = 1000.0 * f.track_s / n;
  return s;
}

frontend::CameraModel frontendCamera(const datasets::Recording& rec) {
  frontend::CameraModel cam;
  cam.pinhole = rec.camera;
  cam.distortion = {rec.distortion.k1, rec.distortion.k2, rec.distortion.p1, rec.distortion.p2};
  return cam;
}

Eigen::Matrix3d integrateGyro(const std::vector<ImuSample>& imu, TimestampNs t0, TimestampNs t1) {
  return odometry::integrateGyro(imu, t0, t1);
}

ImageFrames trackRecordingImages(const frontend::FrontendParams& params, const datasets::Recording& rec,
                                 std::size_t first, const std::vector<ImuSample>& imu,
                                 const std::function<void(int, int)>& progress) {
  if (rec.image_paths.size() != rec.frame_times.size()) {
    throw Error("recording '" + rec.name + "' has " + std::to_string(rec.image_paths.size()) + " images for " +
                std::to_string(rec.frame_times.size()) + " frames; --features images needs an image for every frame");
  }
  const auto tracker = frontend::makeTracker(params, frontendCamera(rec));
  const Eigen::Matrix3d R_i_c = rec.T_i_c.q.toRotationMatrix();
  const std::size_t n = rec.frame_times.size() - std::min(first, rec.frame_times.size());
  ImageFrames out;
  out.frames.reserve(n);
  out.stats.reserve(n);
  for (std::size_t k = first; k < rec.frame_times.size(); ++k) {
    const std::string& path = rec.image_paths[k];
    const Clock::time_point t_read = Clock::now();
    // Grey for every camera: the trackers work on intensity (colour KITTI camera 2 too).
    const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    out.decode_s += secondsSince(t_read);
    if (image.empty()) throw Error(path + ": cannot read or decode the image");

    std::optional<Eigen::Matrix3d> hint;
    if (k > first) {
      // Camera rotation from the IMU's: R_c0_c1 = R_c_i R_i0_i1 R_i_c; x_c1 = R_c0_c1^T x_c0.
      const Eigen::Matrix3d R_i0_i1 = integrateGyro(imu, rec.frame_times[k - 1], rec.frame_times[k]);
      hint = (R_i_c.transpose() * R_i0_i1 * R_i_c).transpose();
    }
    const Clock::time_point t_track = Clock::now();
    out.frames.push_back(tracker->track(rec.frame_times[k], image, hint, path));
    out.track_s += secondsSince(t_track);
    out.stats.push_back(tracker->lastStats());
    if (progress) progress(static_cast<int>(k - first + 1), static_cast<int>(n));
  }
  return out;
}

}  // namespace fcvio::runner
