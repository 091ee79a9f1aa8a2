#pragma once
// SIFT front-end: cv::SIFT keypoints and descriptors each frame, matched to the
// previous frame's inside a search radius around the predicted pixel, with
// Lowe's ratio test in both directions and a mutual (cross) check, then the
// epipolar check. A reported track whose keypoint is not re-detected is
// bridged by Lucas-Kanade for up to sift.lk_bridge_frames frames.

#include <opencv2/features2d.hpp>
#include <vector>

#include "fcvio/frontend/tracker_base.hpp"

namespace fcvio::frontend {

class SiftTracker final : public TrackerBase {
 public:
  /// Throws fcvio::Error for bad frontend.sift.* parameters.
  SiftTracker(const FrontendParams& params, const CameraModel& camera);

  PreparedImage prepare(const cv::Mat& image, const std::string& source = "image") const override;
  FrameObservations trackPrepared(TimestampNs t_ns, PreparedImage prepared,
                                  const std::optional<Eigen::Matrix3d>& R_cur_prev = std::nullopt) override;
  std::string name() const override { return "sift"; }

  /// Keypoints (full-resolution raw pixels) and descriptors of a grey image;
  /// thread-safe.
  void detect(const cv::Mat& grey, std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) const;

 private:
  // Of the previous frame's points, parallel to tracks_:
  cv::Mat descriptors_;           ///< last SIFT descriptor (rows)
  std::vector<cv::Point2f> raw_;  ///< raw pixels
  std::vector<float> strength_;   ///< SIFT response of the last detection
  std::vector<int> bridged_;      ///< consecutive frames followed by Lucas-Kanade instead of a match
  std::vector<cv::Mat> pyramid_;  ///< of the previous image (when bridging is on)

  /// prev_index per current keypoint (-1: no match).
  std::vector<int> match(const std::vector<Eigen::Vector2d>& current, const cv::Mat& descriptors,
                         const std::optional<Eigen::Matrix3d>& R_cur_prev) const;

  struct FramePoints {
    std::vector<cv::Point2f> raw;
    std::vector<float> strength;
    std::vector<int> bridged;
    std::vector<int> prev_index;
    cv::Mat descriptors;
  };
  /// Appends the Lucas-Kanade continuations of reported, unmatched previous points.
  void bridge(const std::vector<cv::Mat>& pyramid, const std::optional<Eigen::Matrix3d>& R_cur_prev,
              FramePoints& points) const;
};

}  // namespace fcvio::frontend
