#include "fcvio/frontend/lk_flow.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace fcvio::frontend {

std::vector<cv::Mat> lkPyramid(const cv::Mat& grey, const KltParams& p) {
  std::vector<cv::Mat> pyramid;
  // tryReuseInputImage = false: the pyramid owns its pixels and outlives `grey`.
  cv::buildOpticalFlowPyramid(grey, pyramid, cv::Size(p.window_px, p.window_px), p.pyramid_levels, true,
                              cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT, false);
  return pyramid;
}

std::vector<bool> lkTrack(const std::vector<cv::Mat>& prev, const std::vector<cv::Mat>& cur,
                          const std::vector<cv::Point2f>& points, std::vector<cv::Point2f>& guess, const KltParams& p,
                          cv::Size image_size) {
  std::vector<bool> ok(points.size(), false);
  if (points.empty()) return ok;
  const cv::Size window(p.window_px, p.window_px);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01);
  std::vector<uchar> ok_fwd, ok_bwd;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(prev, cur, points, guess, ok_fwd, err, window, p.pyramid_levels, criteria,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<cv::Point2f> back = points;
  cv::calcOpticalFlowPyrLK(cur, prev, guess, back, ok_bwd, err, window, p.pyramid_levels, criteria,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  const auto w = static_cast<float>(image_size.width - 1);
  const auto h = static_cast<float>(image_size.height - 1);
  const double max_fb2 = p.max_fb_error_px * p.max_fb_error_px;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const cv::Point2f& q = guess[i];
    const cv::Point2f d = back[i] - points[i];
    ok[i] = ok_fwd[i] != 0 && ok_bwd[i] != 0 && q.x >= 0.0f && q.y >= 0.0f && q.x <= w && q.y <= h &&
            static_cast<double>(d.dot(d)) <= max_fb2;
  }
  return ok;
}

std::vector<cv::Point2f> detectCorners(const cv::Mat& grey, cv::Mat mask, const std::vector<cv::Point2f>& taken,
                                       int wanted, double quality_level, double min_distance_px, cv::Point2f origin) {
  std::vector<cv::Point2f> corners;
  if (wanted <= 0) return corners;
  const int radius = std::max(1, static_cast<int>(min_distance_px));
  for (const cv::Point2f& q : taken) cv::circle(mask, q - origin, radius, cv::Scalar(0), cv::FILLED);
  cv::goodFeaturesToTrack(grey, corners, wanted, quality_level, min_distance_px, mask, 3);
  if (corners.empty()) return corners;
  cv::cornerSubPix(grey, corners, cv::Size(3, 3), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 20, 0.01));
  for (cv::Point2f& q : corners) q += origin;
  return corners;
}

std::vector<Eigen::Vector2d> predictAfterRotation(const std::vector<Eigen::Vector2d>& undistorted,
                                                  const Eigen::Matrix3d& K,
                                                  const std::optional<Eigen::Matrix3d>& R_cur_prev) {
  if (!R_cur_prev) return undistorted;
  // The infinite homography: exact for far points, and the rotation is most
  // of the image motion between two frames in a turn.
  const Eigen::Matrix3d H = K * *R_cur_prev * K.inverse();
  std::vector<Eigen::Vector2d> out;
  out.reserve(undistorted.size());
  for (const Eigen::Vector2d& p : undistorted) {
    const Eigen::Vector3d q = H * p.homogeneous();
    out.push_back(q.z() > 1e-9 ? Eigen::Vector2d(q.hnormalized()) : p);
  }
  return out;
}

std::vector<cv::Point2f> guessAfterRotation(const std::vector<cv::Point2f>& raw,
                                            const std::vector<Eigen::Vector2d>& undistorted, const Eigen::Matrix3d& K,
                                            const std::optional<Eigen::Matrix3d>& R_cur_prev) {
  std::vector<cv::Point2f> guess = raw;
  if (!R_cur_prev) return guess;
  const std::vector<Eigen::Vector2d> predicted = predictAfterRotation(undistorted, K, R_cur_prev);
  for (std::size_t i = 0; i < guess.size(); ++i) {
    const Eigen::Vector2d d = predicted[i] - undistorted[i];
    guess[i] += cv::Point2f(static_cast<float>(d.x()), static_cast<float>(d.y()));
  }
  return guess;
}

}  // namespace fcvio::frontend
