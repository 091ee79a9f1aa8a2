#pragma once
// Pyramidal Lucas-Kanade with a forward-backward check, shared by the KLT
// tracker and the SIFT tracker's bridge over missed detections.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "fcvio/frontend/frontend_params.hpp"

namespace fcvio::frontend {

/// The image pyramid cv::calcOpticalFlowPyrLK reuses (window and levels of `p`).
std::vector<cv::Mat> lkPyramid(const cv::Mat& grey, const KltParams& p);

/// Tracks `points` from `prev` to `cur`. `guess` holds the initial positions
/// on input and the tracked ones on output. A point is kept when both
/// directions converge, it lands inside the image and tracking back ends
/// within p.max_fb_error_px of where it started.
std::vector<bool> lkTrack(const std::vector<cv::Mat>& prev, const std::vector<cv::Mat>& cur,
                          const std::vector<cv::Point2f>& points, std::vector<cv::Point2f>& guess, const KltParams& p,
                          cv::Size image_size);

/// New corners for Lucas-Kanade tracks, strongest first: cv::goodFeaturesToTrack
/// on `grey` within `mask` (both the region of the image starting at
/// `origin`), at least min_distance_px from each other and from every `taken`
/// point, refined by cv::cornerSubPix. The quality threshold is relative to
/// the strongest corner inside the mask. `taken` and the result are image
/// pixels; `mask` is written (the taken points blocked).
std::vector<cv::Point2f> detectCorners(const cv::Mat& grey, cv::Mat mask, const std::vector<cv::Point2f>& taken,
                                       int wanted, double quality_level, double min_distance_px,
                                       cv::Point2f origin = {0.0f, 0.0f});

/// Undistorted pixels where a far point seen at `undistorted` in the previous
/// frame appears after the rotation R_cur_prev, through the infinite
/// homography K R K^-1 (the same pixels without a rotation).
std::vector<Eigen::Vector2d> predictAfterRotation(const std::vector<Eigen::Vector2d>& undistorted,
                                                  const Eigen::Matrix3d& K,
                                                  const std::optional<Eigen::Matrix3d>& R_cur_prev);

/// Initial guesses for tracking `raw` into the current image: each raw pixel
/// moved by the rotation-predicted motion of its undistorted pixel (exact
/// without distortion, close enough with it); `raw` itself without a rotation.
std::vector<cv::Point2f> guessAfterRotation(const std::vector<cv::Point2f>& raw,
                                            const std::vector<Eigen::Vector2d>& undistorted, const Eigen::Matrix3d& K,
                                            const std::optional<Eigen::Matrix3d>& R_cur_prev);

}  // namespace fcvio::frontend
