#pragma once
// Corners on the road surface ahead of the car (frontend.road_corridor,
// frontend_params.hpp): detected inside a corridor of the image with a
// threshold relative to the corridor's own strongest corner, followed frame
// to frame by Lucas-Kanade apart from the trackers' own points, and reported
// road_only. Nothing here touches the report: its ids come from their own
// range (kRoadCorridorTrackIdOffset, core/types.hpp), its points enter neither the epipolar check
// nor the bucketing.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/frontend/camera_model.hpp"
#include "fcvio/frontend/frontend_params.hpp"
#include "fcvio/frontend/undistort.hpp"

namespace fcvio::frontend {

class RoadCorridorTracker {
 public:
  /// Throws fcvio::Error for bad parameters.
  RoadCorridorTracker(const RoadCorridorParams& params, const KltParams& lk, const CameraModel& camera);

  bool enabled() const { return params_.corners > 0; }

  /// Follows the previous frame's corridor corners into this frame (`pyramid`
  /// of `grey`, lkPyramid with the same KltParams), tops them up with new
  /// corners, and appends every followed corner to `out` as a road_only
  /// observation (undistorted pixel). Returns how many it appended.
  int track(const cv::Mat& grey, const std::vector<cv::Mat>& pyramid, const std::optional<Eigen::Matrix3d>& R_cur_prev,
            std::vector<FeatureObservation>& out);

  /// Raw pixels inside the corridor: 255, else 0 (the camera's size).
  const cv::Mat& mask();

 private:
  void detect(const cv::Mat& grey, std::vector<cv::Point2f>& raw, std::vector<std::uint64_t>& ids);

  RoadCorridorParams params_;
  KltParams lk_;
  CameraModel camera_;
  PixelUndistorter undistorter_;
  cv::Mat mask_;                  ///< built on first use
  cv::Mat detect_mask_;           ///< the mask eroded by the detector's reach
  cv::Rect roi_;                  ///< bounding box of detect_mask_
  std::vector<cv::Mat> pyramid_;  ///< of the previous frame
  std::vector<cv::Point2f> raw_;  ///< the previous frame's corners
  std::vector<Eigen::Vector2d> undistorted_;
  std::vector<std::uint64_t> ids_;
  std::uint64_t next_id_ = kRoadCorridorTrackIdOffset;
};

}  // namespace fcvio::frontend
