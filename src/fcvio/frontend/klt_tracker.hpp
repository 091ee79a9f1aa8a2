#pragma once
// Corner front-end: good-features-to-track corners followed by pyramidal
// Lucas-Kanade, kept only when tracking back lands within max_fb_error_px of
// the start (forward-backward check), then the epipolar check; when fewer than
// klt.redetect_fraction of max_corners remain, new corners top the set up to
// max_corners away from the tracked ones.

#include <opencv2/core.hpp>
#include <vector>

#include "fcvio/frontend/tracker_base.hpp"

namespace fcvio::frontend {

class KltTracker final : public TrackerBase {
 public:
  /// Throws fcvio::Error for bad frontend.klt.* parameters.
  KltTracker(const FrontendParams& params, const CameraModel& camera);

  PreparedImage prepare(const cv::Mat& image, const std::string& source = "image") const override;
  FrameObservations trackPrepared(TimestampNs t_ns, PreparedImage prepared,
                                  const std::optional<Eigen::Matrix3d>& R_cur_prev = std::nullopt) override;
  std::string name() const override { return "klt"; }

 private:
  std::vector<cv::Mat> pyramid_;  ///< of the previous frame
  std::vector<cv::Point2f> raw_;  ///< previous frame's points, raw pixels (parallel to tracks_)

  /// Tracks raw_ into the current pyramid; fills `tracked` and `prev_index`.
  void trackPrevious(const std::vector<cv::Mat>& pyramid, const std::optional<Eigen::Matrix3d>& R_cur_prev,
                     std::vector<cv::Point2f>& tracked, std::vector<int>& prev_index) const;
};

}  // namespace fcvio::frontend
