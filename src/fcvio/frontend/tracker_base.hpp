#pragma once
// What the SIFT and KLT trackers share: input checks, undistortion, the
// epipolar check, track ids and the bucketed report. A derived tracker finds
// the points of the new frame and, for each, the index of the previous-frame
// point it continues (or -1); finishFrame() does the rest.

#include <cstdint>
#include <vector>

#include "fcvio/frontend/road_corridor.hpp"
#include "fcvio/frontend/tracker.hpp"
#include "fcvio/frontend/undistort.hpp"

namespace fcvio::frontend {

class TrackerBase : public FeatureTracker {
 public:
  TrackerBase(const FrontendParams& params, const CameraModel& camera);
  const TrackerStats& lastStats() const override { return stats_; }
  cv::Mat greyImage(const cv::Mat& image, const std::string& source) const override;

 protected:
  struct Track {
    std::uint64_t id = 0;
    int length = 1;        ///< frames followed, this one included
    int reported_age = 0;  ///< consecutive frames reported, this one included (0: not reported)
    int road_age = 0;      ///< consecutive frames reported in the road quota (0: not)
  };

  /// Undistorted pixels where a far point seen at `undistorted` in the
  /// previous frame appears after the rotation (the same pixels without one).
  std::vector<Eigen::Vector2d> predict(const std::vector<Eigen::Vector2d>& undistorted,
                                       const std::optional<Eigen::Matrix3d>& R_cur_prev) const;

  /// Initial guesses for tracking `raw` into the current image: each raw pixel
  /// moved by the rotation-predicted motion of its undistorted pixel (exact
  /// without distortion, close enough with it); `raw` itself without a rotation.
  std::vector<cv::Point2f> guessAfterRotation(const std::vector<cv::Point2f>& raw,
                                              const std::vector<Eigen::Vector2d>& undistorted,
                                              const std::optional<Eigen::Matrix3d>& R_cur_prev) const;

  /// Sets prev_index[i] = -1 for continuations (prev_index[i] >= 0) that fail
  /// the epipolar check between the previous and the current undistorted
  /// pixels; returns how many. Needs 8 continuations, else keeps all.
  int rejectEpipolarOutliers(const std::vector<Eigen::Vector2d>& current, std::vector<int>& prev_index) const;

  /// Assigns ids (continued or new), selects the report, and makes the current
  /// points the previous ones. `strength` ranks new points (larger better).
  FrameObservations finishFrame(TimestampNs t_ns, std::vector<Eigen::Vector2d> current,
                                const std::vector<int>& prev_index, const std::vector<float>& strength,
                                int epipolar_rejected);

  /// Appends the road corridor's corners (frontend.road_corridor) to `out`
  /// after finishFrame: `grey` and its Lucas-Kanade `pyramid` are this
  /// frame's. Does nothing when the corridor is off.
  void addRoadCorridor(const cv::Mat& grey, const std::vector<cv::Mat>& pyramid,
                       const std::optional<Eigen::Matrix3d>& R_cur_prev, FrameObservations& out);

  FrontendParams params_;
  CameraModel camera_;
  PixelUndistorter undistorter_;
  std::vector<Track> tracks_;                 ///< of the previous frame's points
  std::vector<Eigen::Vector2d> undistorted_;  ///< of the previous frame's points
  bool has_previous_ = false;
  TrackerStats stats_;
  RoadCorridorTracker corridor_;

 private:
  std::uint64_t next_id_ = 0;
};

}  // namespace fcvio::frontend
