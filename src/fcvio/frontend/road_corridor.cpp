#include "fcvio/frontend/road_corridor.hpp"

#include <opencv2/imgproc.hpp>

#include "fcvio/core/error.hpp"
#include "fcvio/frontend/lk_flow.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::frontend {

RoadCorridorTracker::RoadCorridorTracker(const RoadCorridorParams& params, const KltParams& lk,
                                         const CameraModel& camera)
    : params_(params), lk_(lk), camera_(camera), undistorter_(camera) {
  const RoadCorridorParams& p = params;
  if (p.corners < 0 || !(p.min_below_axis_deg >= 0.0 && p.min_below_axis_deg < 90.0) || !(p.max_lateral_ratio >= 0.0) ||
      !(p.quality_level > 0.0 && p.quality_level < 1.0) || !(p.min_distance_px >= 0.0) ||
      !(p.redetect_fraction >= 0.0 && p.redetect_fraction <= 1.0)) {
    throw Error(
        "frontend.road_corridor: corners must be >= 0, min_below_axis_deg in [0, 90), max_lateral_ratio >= 0, "
        "quality_level in (0, 1), min_distance_px >= 0, redetect_fraction in [0, 1]");
  }
}

const cv::Mat& RoadCorridorTracker::mask() {
  if (!mask_.empty()) return mask_;
  const int w = camera_.pinhole.width, h = camera_.pinhole.height;
  // The corridor is defined on undistorted pixels (a level road's geometry);
  // the detector runs on the raw image, so every raw pixel is undistorted once.
  std::vector<cv::Point2f> raw;
  raw.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) raw.emplace_back(static_cast<float>(x), static_cast<float>(y));
  }
  const std::vector<Eigen::Vector2d> undistorted = undistorter_.undistort(raw);
  mask_ = cv::Mat(h, w, CV_8U, cv::Scalar(0));
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (geometry::inRoadBand(undistorted[i], camera_.pinhole.K, params_.min_below_axis_deg,
                             params_.max_lateral_ratio)) {
      mask_.at<uchar>(static_cast<int>(raw[i].y), static_cast<int>(raw[i].x)) = 255;
    }
  }
  // Detection sees a corner's 3x3 block and its 3x3 Sobel kernels: eroded by
  // that much, no response inside looks at a pixel outside, so the corridor's
  // strongest corner (the quality reference) is the corridor's own.
  cv::erode(mask_, detect_mask_, cv::Mat(), cv::Point(-1, -1), 3);
  roi_ = cv::boundingRect(detect_mask_);
  return mask_;
}

void RoadCorridorTracker::detect(const cv::Mat& grey, std::vector<cv::Point2f>& raw, std::vector<std::uint64_t>& ids) {
  mask();
  if (roi_.area() == 0) return;
  // Within the ROI and its mask the quality threshold is relative to the
  // corridor's strongest corner: asphalt's weak corners count, the scene's
  // strong ones elsewhere do not set the bar.
  const cv::Point2f origin(static_cast<float>(roi_.x), static_cast<float>(roi_.y));
  for (const cv::Point2f& q :
       detectCorners(grey(roi_), detect_mask_(roi_).clone(), raw, params_.corners - static_cast<int>(raw.size()),
                     params_.quality_level, params_.min_distance_px, origin)) {
    raw.push_back(q);
    ids.push_back(next_id_++);
  }
}

int RoadCorridorTracker::track(const cv::Mat& grey, const std::vector<cv::Mat>& pyramid,
                               const std::optional<Eigen::Matrix3d>& R_cur_prev, std::vector<FeatureObservation>& out) {
  if (!enabled()) return 0;
  if (grey.empty() || pyramid.empty()) throw Error("RoadCorridorTracker::track: no image or pyramid");
  std::vector<cv::Point2f> raw;
  std::vector<std::uint64_t> ids;
  if (!raw_.empty() && !pyramid_.empty()) {
    std::vector<cv::Point2f> guess = guessAfterRotation(raw_, undistorted_, camera_.pinhole.K, R_cur_prev);
    const std::vector<bool> ok =
        lkTrack(pyramid_, pyramid, raw_, guess, lk_, cv::Size(camera_.pinhole.width, camera_.pinhole.height));
    for (std::size_t i = 0; i < raw_.size(); ++i) {
      if (!ok[i]) continue;
      raw.push_back(guess[i]);
      ids.push_back(ids_[i]);
    }
  }
  if (static_cast<double>(raw.size()) < params_.redetect_fraction * params_.corners || raw.empty()) {
    detect(grey, raw, ids);
  }
  std::vector<Eigen::Vector2d> undistorted = undistorter_.undistort(raw);
  for (std::size_t i = 0; i < raw.size(); ++i) out.push_back({ids[i], undistorted[i], true});
  raw_ = std::move(raw);
  undistorted_ = std::move(undistorted);
  ids_ = std::move(ids);
  pyramid_ = pyramid;  // shares the buffers: the caller's pyramid is not written again
  return static_cast<int>(raw_.size());
}

}  // namespace fcvio::frontend
