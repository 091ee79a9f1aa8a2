#include "fcvio/frontend/lk_flow.hpp"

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

}  // namespace fcvio::frontend
