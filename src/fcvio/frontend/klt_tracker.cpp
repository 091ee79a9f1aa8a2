#include "fcvio/frontend/klt_tracker.hpp"

#include <opencv2/imgproc.hpp>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/frontend/lk_flow.hpp"

namespace fcvio::frontend {
namespace {

void checkParams(const KltParams& p) {
  const auto bad = [](const std::string& key, const std::string& why) {
    throw Error("frontend.klt." + key + ": " + why);
  };
  if (p.max_corners < 1) bad("max_corners", "must be >= 1");
  if (!(p.quality_level > 0.0 && p.quality_level < 1.0)) bad("quality_level", "must be in (0, 1)");
  if (!(p.min_distance_px >= 0.0)) bad("min_distance_px", "must be >= 0");
  if (p.window_px < 5 || p.window_px % 2 == 0) bad("window_px", "must be odd and >= 5");
  if (p.pyramid_levels < 0 || p.pyramid_levels > 8) bad("pyramid_levels", "must be in [0, 8]");
  if (!(p.max_fb_error_px > 0.0)) bad("max_fb_error_px", "must be > 0");
  if (!(p.redetect_fraction >= 0.0 && p.redetect_fraction <= 1.0)) bad("redetect_fraction", "must be in [0, 1]");
}

}  // namespace

KltTracker::KltTracker(const FrontendParams& params, const CameraModel& camera) : TrackerBase(params, camera) {
  checkParams(params.klt);
}

void KltTracker::trackPrevious(const std::vector<cv::Mat>& pyramid, const std::optional<Eigen::Matrix3d>& R_cur_prev,
                               std::vector<cv::Point2f>& tracked, std::vector<int>& prev_index) const {
  if (raw_.empty()) return;
  std::vector<cv::Point2f> guess = guessAfterRotation(raw_, undistorted_, R_cur_prev);
  const std::vector<bool> ok =
      lkTrack(pyramid_, pyramid, raw_, guess, params_.klt, cv::Size(camera_.pinhole.width, camera_.pinhole.height));
  for (std::size_t i = 0; i < raw_.size(); ++i) {
    if (!ok[i]) continue;
    tracked.push_back(guess[i]);
    prev_index.push_back(static_cast<int>(i));
  }
}

PreparedImage KltTracker::prepare(const cv::Mat& image, const std::string& source) const {
  PreparedImage prepared;
  prepared.grey = greyImage(image, source);
  prepared.pyramid = lkPyramid(prepared.grey, params_.klt);
  return prepared;
}

FrameObservations KltTracker::trackPrepared(TimestampNs t_ns, PreparedImage prepared,
                                            const std::optional<Eigen::Matrix3d>& R_cur_prev) {
  if (prepared.grey.empty() || prepared.pyramid.empty()) {
    throw Error("KltTracker::trackPrepared: the image was not prepared");
  }
  const cv::Mat& grey = prepared.grey;
  const KltParams& p = params_.klt;
  std::vector<cv::Mat> pyramid = std::move(prepared.pyramid);

  std::vector<cv::Point2f> raw;
  std::vector<int> prev_index;
  if (has_previous_) trackPrevious(pyramid, R_cur_prev, raw, prev_index);
  std::vector<Eigen::Vector2d> current = undistorter_.undistort(raw);
  const int rejected = rejectEpipolarOutliers(current, prev_index);
  // Epipolar outliers end their track: drop them rather than restart them.
  std::vector<cv::Point2f> kept;
  std::vector<int> kept_index;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (prev_index[i] < 0) continue;
    kept.push_back(raw[i]);
    kept_index.push_back(prev_index[i]);
  }
  // Tracked points keep their rank ahead of new corners (bucketing prefers them anyway).
  std::vector<float> strength(kept.size(), 2.0f);

  const int wanted = p.max_corners - static_cast<int>(kept.size());
  const bool detect = static_cast<double>(kept.size()) < p.redetect_fraction * p.max_corners;
  if (wanted > 0 && (detect || kept.empty())) {
    const std::vector<cv::Point2f> corners = detectCorners(grey, cv::Mat(grey.size(), CV_8U, cv::Scalar(255)), kept,
                                                           wanted, p.quality_level, p.min_distance_px);
    // Strongest first.
    for (std::size_t k = 0; k < corners.size(); ++k) {
      kept.push_back(corners[k]);
      kept_index.push_back(-1);
      strength.push_back(1.0f - static_cast<float>(k) / static_cast<float>(corners.size()));
    }
  }
  raw_ = kept;
  pyramid_ = std::move(pyramid);
  FrameObservations out = finishFrame(t_ns, undistorter_.undistort(kept), kept_index, strength, rejected);
  addRoadCorridor(grey, pyramid_, R_cur_prev, out);
  return out;
}

}  // namespace fcvio::frontend
