#pragma once
// Raw (distorted) pixels to pixels of the undistorted pinhole camera with the
// same K, via cv::undistortPoints; the identity when there is no distortion.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "fcvio/frontend/camera_model.hpp"

namespace fcvio::frontend {

class PixelUndistorter {
 public:
  explicit PixelUndistorter(const CameraModel& camera);

  bool isIdentity() const { return identity_; }
  std::vector<Eigen::Vector2d> undistort(const std::vector<cv::Point2f>& raw) const;

 private:
  bool identity_ = true;
  cv::Matx33d K_;
  cv::Vec4d distortion_;
};

}  // namespace fcvio::frontend
