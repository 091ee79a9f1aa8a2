#pragma once
// Pyramidal Lucas-Kanade with a forward-backward check, shared by the KLT
// tracker and the SIFT tracker's bridge over missed detections.

#include <opencv2/core.hpp>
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

}  // namespace fcvio::frontend
