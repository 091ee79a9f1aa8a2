#include "fcvio/frontend/undistort.hpp"

#include <opencv2/calib3d.hpp>

namespace fcvio::frontend {

PixelUndistorter::PixelUndistorter(const CameraModel& camera)
    : identity_(camera.distortion.isZero()),
      distortion_(camera.distortion.k1, camera.distortion.k2, camera.distortion.p1, camera.distortion.p2) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) K_(r, c) = camera.pinhole.K(r, c);
  }
}

std::vector<Eigen::Vector2d> PixelUndistorter::undistort(const std::vector<cv::Point2f>& raw) const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(raw.size());
  if (identity_ || raw.empty()) {
    for (const cv::Point2f& p : raw) out.emplace_back(p.x, p.y);
    return out;
  }
  // OpenCV's default 5 iterations leave ~0.1 px near the corners of a
  // wide-angle EuRoC image (k1 = -0.28); iterate to well below a pixel.
  std::vector<cv::Point2d> src(raw.begin(), raw.end()), dst;
  cv::undistortPoints(src, dst, K_, distortion_, cv::noArray(), K_,
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-10));
  for (const cv::Point2d& p : dst) out.emplace_back(p.x, p.y);
  return out;
}

}  // namespace fcvio::frontend
