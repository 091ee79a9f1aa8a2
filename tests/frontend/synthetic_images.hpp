#pragma once
// Synthetic test images for the front-end: seeded random textured blobs, and
// the same scene moved by a known homography.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <string>

#include "fcvio/frontend/camera_model.hpp"
#include "fcvio/frontend/frontend_params.hpp"

namespace fcvio::synth {

/// Front-end parameters of `type` with the report alone: the road quota and
/// the road corridor off (their own tests turn them on).
inline frontend::FrontendParams reportOnlyParams(const std::string& type) {
  frontend::FrontendParams p;
  p.type = type;
  p.road_quota.features = 0;
  p.road_corridor.corners = 0;
  return p;
}

/// Grey image of random ellipses and rectangles of random grey levels on a
/// noisy background, blurred a little (sharp edges alias under warping).
inline cv::Mat texturedImage(int width, int height, std::uint64_t seed, int shapes = 900) {
  cv::RNG rng(seed);
  cv::Mat img(height, width, CV_8U, cv::Scalar(110));
  for (int i = 0; i < shapes; ++i) {
    const cv::Point c(rng.uniform(-20, width + 20), rng.uniform(-20, height + 20));
    const cv::Scalar grey(rng.uniform(0, 256));
    if (rng.uniform(0, 2) == 0) {
      cv::ellipse(img, c, cv::Size(rng.uniform(3, 22), rng.uniform(3, 22)), rng.uniform(0.0, 180.0), 0, 360, grey,
                  cv::FILLED, cv::LINE_AA);
    } else {
      const cv::Point d(rng.uniform(4, 30), rng.uniform(4, 30));
      cv::rectangle(img, c, c + d, grey, cv::FILLED, cv::LINE_AA);
    }
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  return img;
}

/// `image` moved by H: the pixel p of `image` is at H p in the result.
inline cv::Mat warped(const cv::Mat& image, const Eigen::Matrix3d& H) {
  cv::Mat Hcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
  }
  cv::Mat out;
  cv::warpPerspective(image, out, Hcv, image.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
  return out;
}

inline Eigen::Vector2d apply(const Eigen::Matrix3d& H, const Eigen::Vector2d& p) {
  return (H * p.homogeneous()).hnormalized();
}

/// A small homography: rotation by `angle_rad` about the image centre, a
/// slight zoom and a shift.
inline Eigen::Matrix3d smallHomography(int width, int height, double angle_rad, double zoom, double dx, double dy) {
  const double cx = width / 2.0, cy = height / 2.0;
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity(), Ti = Eigen::Matrix3d::Identity();
  T(0, 2) = cx;
  T(1, 2) = cy;
  Ti(0, 2) = -cx;
  Ti(1, 2) = -cy;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(0, 0) = zoom * std::cos(angle_rad);
  R(0, 1) = -zoom * std::sin(angle_rad);
  R(1, 0) = zoom * std::sin(angle_rad);
  R(1, 1) = zoom * std::cos(angle_rad);
  R(0, 2) = dx;
  R(1, 2) = dy;
  return T * R * Ti;
}

inline frontend::CameraModel testCamera(int width, int height) {
  frontend::CameraModel cam;
  cam.pinhole.K << 500.0, 0.0, width / 2.0, 0.0, 500.0, height / 2.0, 0.0, 0.0, 1.0;
  cam.pinhole.width = width;
  cam.pinhole.height = height;
  return cam;
}

}  // namespace fcvio::synth
